#pragma once
/// @file Private: the SLICOT 5.0 Fortran routines twip calls, declared for C++.
///
/// Fortran calling convention (gfortran, Debian libslicot 5.0, default INTEGER/LOGICAL = 4 bytes):
/// - every argument is passed by pointer; matrices are column-major with a leading dimension;
/// - each CHARACTER argument adds a hidden length argument (size_t since gfortran 8), appended
///   after all regular arguments in the order the CHARACTER arguments appear;
/// - LOGICAL arrays are arrays of Fortran default LOGICAL, i.e. int.
/// Argument lists follow the routine headers of SLICOT 5.0 (SB01BD.f, SB02OD.f, SB03MD.f).
/// Callers live in src/design/*.cpp; nothing outside that directory includes this header.
#include <cstddef>

extern "C" {

/// SB01BD: pole assignment by state feedback F such that eig(A + B F) = {WR + i WI}.
/// Eigenvalues of A with real part < ALPHA (continuous time) are left untouched.
void sb01bd_(const char* dico, const int* n, const int* m, const int* np, const double* alpha,
             double* a, const int* lda, const double* b, const int* ldb, double* wr, double* wi,
             int* nfp, int* nap, int* nup, double* f, const int* ldf, double* z, const int* ldz,
             const double* tol, double* dwork, const int* ldwork, int* iwarn, int* info,
             std::size_t dico_len);

/// SB02OD: continuous/discrete algebraic Riccati equation by generalized Schur vectors,
/// continuous case Q + A'X + XA - (L + XB) R^-1 (L + XB)' = 0.
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo,
             const char* jobl, const char* sort, const int* n, const int* m, const int* p,
             const double* a, const int* lda, const double* b, const int* ldb, double* q,
             const int* ldq, double* r, const int* ldr, double* l, const int* ldl, double* rcond,
             double* x, const int* ldx, double* alfar, double* alfai, double* beta, double* s,
             const int* lds, double* t, const int* ldt, double* u, const int* ldu,
             const double* tol, int* iwork, double* dwork, const int* ldwork, int* bwork,
             int* info, std::size_t dico_len, std::size_t jobb_len, std::size_t fact_len,
             std::size_t uplo_len, std::size_t jobl_len, std::size_t sort_len);

/// SB03MD: Lyapunov equation, continuous case op(A)' X + X op(A) = scale C (C symmetric,
/// overwritten by X).
void sb03md_(const char* dico, const char* job, const char* fact, const char* trana,
             const int* n, double* a, const int* lda, double* u, const int* ldu, double* c,
             const int* ldc, double* scale, double* sep, double* ferr, double* wr, double* wi,
             int* iwork, double* dwork, const int* ldwork, int* info, std::size_t dico_len,
             std::size_t job_len, std::size_t fact_len, std::size_t trana_len);

}  // extern "C"
