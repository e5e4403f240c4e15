"""Compiler options shared by eval's packages."""

# gcc 12 reports false -W(maybe-)uninitialized inside its own AVX-512 intrinsics when they are
# inlined from Eigen (GCC bug 105593, fixed in gcc 13); silence only those two for targets that
# compile Eigen code.
EIGEN_COPTS = [
    "-Wno-uninitialized",
    "-Wno-maybe-uninitialized",
]
