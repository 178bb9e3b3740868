#pragma once
//! \file
//! Files of segmentations: the Princeton Segmentation Benchmark's .seg (one integer label per
//! line, one line per face of the mesh in its face order) and a coloured PLY for MeshLab.
#include "curv/core/surface.h"
#include "curv/export.h"

#include <string>
#include <vector>

namespace curv::segment {

//! Reads a .seg file strictly: exactly `expected_faces` lines (a final newline is optional, a
//! trailing empty line is not a label), each one non-negative decimal integer with optional
//! surrounding blanks (spaces, tabs, a CR before the newline). Labels need not be compact.
//! \throw InputError "<file>:<line>: <reason>" for a missing, empty, non-integer, negative or
//! out-of-range label, or a count of lines that differs from `expected_faces`; "<file>: ..." when
//! the file cannot be read. Messages are one line: an offending token is cut at 40 bytes and bytes
//! outside printable ASCII are shown as \xNN.
CURV_API std::vector<int> read_seg(const std::string& path, int expected_faces);

//! The same from memory; `name` is used in messages.
CURV_API std::vector<int> parse_seg(const std::string& name, const std::string& text,
                                    int expected_faces);

//! Writes labels one per line, atomically. \throw OutputError, UsageError for a negative label.
CURV_API void write_seg(const std::string& path, const std::vector<int>& labels);

//! The text write_seg writes.
CURV_API std::string format_seg(const std::vector<int>& labels);

struct ColoredPlyOptions {
  bool ascii = false;  //!< ascii instead of binary little-endian
};

//! A PLY MeshLab opens with face colours: vertices `x y z` (double), faces `vertex_indices`
//! (list uchar int) and `red green blue` (uchar) from region_color(face_label[f]), one face per
//! triangle of `mesh`, atomically. \throw OutputError, UsageError if sizes differ or a label is
//! negative.
CURV_API void write_segmentation_ply(const std::string& path, const Surface& mesh,
                                     const std::vector<int>& face_label,
                                     const ColoredPlyOptions& options = {});

}  // namespace curv::segment
