#pragma once
//! \file
//! CURV_API: what the shared libraries libcurv, libcurv_segment and libcurv_render export.
//!
//! The libraries are built with hidden symbol visibility (-fvisibility=hidden and
//! -fvisibility-inlines-hidden), so a program reaches a function, class or variable only if its
//! declaration in an installed header carries CURV_API; everything else (namespace curv::detail,
//! the private headers beside the sources) stays inside its library. A class marked CURV_API
//! exports all its members, its type information and its virtual table (the exceptions of
//! error.h are caught across library boundaries). Inline functions and templates need no mark.
//!
//! ELF platforms only (the libraries need Linux): the same default-visibility attribute serves
//! the library that defines a symbol and the programs that use it. Without GCC or Clang the mark
//! is empty.

#if defined(__GNUC__) || defined(__clang__)
#define CURV_API __attribute__((visibility("default")))
#else
#define CURV_API
#endif
