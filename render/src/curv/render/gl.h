#pragma once
//! \file
//! Private to the render library's .cpp files: the one place that includes the OSMesa and
//! OpenGL headers (GL_GLEXT_PROTOTYPES is defined by the build for the whole library).
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
// osmesa.h brings GL/gl.h, which glext.h needs first.
// clang-format off
#include <GL/osmesa.h>
#include <GL/glext.h>
// clang-format on
