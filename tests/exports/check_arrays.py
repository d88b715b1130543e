"""Reads twip's .npz (numpy.load) and .mat (scipy.io.loadmat) exports and checks every array
against the command's JSON output bit for bit (tests/test_exports.cpp runs this).

usage: check_arrays.py OUTPUT.json OUTPUT.npz OUTPUT.mat
Prints one line per checked array; exits 1 with the difference on the first mismatch."""
import json
import sys

import numpy as np
import scipy.io


def bits(a):
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).view(np.uint64)


def same(name, got, want):
    got, want = np.asarray(got), np.asarray(want)
    if got.shape != want.shape or not np.array_equal(bits(got), bits(want)):
        sys.exit("%s: %r != JSON %r" % (name, got, want))


def check(name, npz, mat, value):
    if name.endswith("eigenvalues"):
        want = np.array([complex(re, im) for re, im in value])
        z = npz[name]
        if z.dtype != np.complex128:
            sys.exit("%s: npz dtype %s, not complex128" % (name, z.dtype))
        same(name + ".real (npz)", z.real, want.real)
        same(name + ".imag (npz)", z.imag, want.imag)
        same(name + ".real (mat)", mat[name].ravel().real, want.real)
        same(name + ".imag (mat)", mat[name].ravel().imag, want.imag)
    elif name in ("states", "inputs"):
        key = name[:-1] + "_names"
        if [str(s) for s in npz[key]] != value:
            sys.exit("%s: npz %r != JSON %r" % (key, list(npz[key]), value))
        got = [str(c[0]) for c in mat[key].ravel()]
        if got != value:
            sys.exit("%s: mat %r != JSON %r" % (key, got, value))
        name = key
    elif isinstance(value, int) and not isinstance(value, bool):  # a rank: int64 in both
        for kind, got in (("npz", npz[name]), ("mat", mat[name])):
            if got.dtype != np.int64 or got.ravel().tolist() != [value]:
                sys.exit("%s (%s): %r (%s) != JSON integer %r" % (name, kind, got, got.dtype, value))
    elif isinstance(value, list):  # a matrix: the same shape in both files
        same(name + " (npz)", npz[name], np.array(value))
        same(name + " (mat)", mat[name], np.array(value))
    else:
        return
    print("equal to the last bit: %s" % name)


def main(json_path, npz_path, mat_path):
    with open(json_path) as f:
        out = json.load(f)
    npz = np.load(npz_path)
    mat = scipy.io.loadmat(mat_path)
    for name, value in out.items():
        check(name, npz, mat, value)
    if "K" in out:  # the files' K and model reproduce the JSON's closed loop (LAPACK ~1e-12)
        closed = np.sort_complex(np.linalg.eigvals(npz["A"] - npz["B"] @ npz["K"]))
        want = np.sort_complex(npz["closed_loop_eigenvalues"])
        err = np.max(np.abs(closed - want)) / np.max(np.abs(want))
        if not err < 1e-9:
            sys.exit("eig(A - B K) differs from closed_loop_eigenvalues by %g (relative)" % err)
        print("eig(A - B K) of the npz arrays = closed_loop_eigenvalues (relative %.1e)" % err)


if __name__ == "__main__":
    main(*sys.argv[1:4])
