"""The dense arithmetic of a batched Radau IIA step, written against the Python array API.

The step's linear algebra on a case axis: the Newton matrices gamma M - h J and lambda M - h J
and their stacked inverses, the correction of the stages through the eigen-split of A^-1, the
scaled norm of a correction and Hairer's error estimate (Hairer & Wanner, IV.8). Every
function takes its arrays in the namespace they come from (:func:`namespace`: numpy's for
numpy arrays) and uses only what the array API standard defines, so that an array library
that implements it (on a GPU, say) could carry a batch's arithmetic unchanged; the
bookkeeping around it (which cases iterate, retries, counts) stays numpy's. The method's
constants are numpy's and are moved into the namespace where they are used.
``tests/solver/test_batch_arithmetic.py`` runs every function on ``array_api_strict``,
which implements the standard and nothing more, against numpy.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bendoframe.solver.radau_iia import A_INV, FROM_EIGEN, GAMMA, LAMBDA, TO_EIGEN, E


def namespace(x: Any) -> Any:
    """The array API namespace of ``x`` (numpy for numpy arrays)."""
    return x.__array_namespace__()


def newton_matrices(h, mass, force_y) -> tuple[Any, Any]:
    """gamma M - h J and lambda M - h J for each case: ``h`` (B,), ``mass`` and ``force_y`` (B, n, n)."""
    stiff = h[:, None, None] * force_y
    return GAMMA * mass - stiff, LAMBDA * mass - stiff  # the second complex


def stage_correction(dphi, frames, Z, differential, h, forces, inv_real, inv_cplx):
    """Newton's correction of the stages (B, 3, n): the change of the balanced quantities
    ``A^-1 (Phi(Y) - Phi(y_n)) + G A^-1 Z`` on the differential rows (``differential``: 1 there,
    0 on the algebraic ones) less ``h F(Y)``, split by the eigenvectors of A^-1 into one real
    and one complex system, the matrices' inverses applied as products."""
    xp = namespace(Z)
    a_inv, to_eigen = xp.asarray(A_INV), xp.asarray(TO_EIGEN)
    change = (a_inv @ dphi) + (frames @ (a_inv @ Z)[..., None])[..., 0]
    transformed = to_eigen @ (change * differential - h[:, None, None] * forces)
    w_real = (inv_real @ -transformed[:, 0, :, None])[..., 0]
    pair = transformed[:, 1, :] + 1j * transformed[:, 2, :]
    w_cplx = (inv_cplx @ -pair[..., None])[..., 0]
    w = xp.stack([w_real, xp.real(w_cplx), xp.imag(w_cplx)], axis=1)
    return xp.asarray(FROM_EIGEN) @ w


def newton_norm(mass_rows, dZ, measured, scale_m, scale_y, size):
    """The scaled RMS norm of a correction ``dZ`` (B, 3, n): its masses ``mass_rows @ dZ`` over
    the mass scale ``scale_m`` (B,), and its measured entries (indices ``measured``) over
    ``scale_y`` (B, len(measured)); ``size`` entries per stage."""
    xp = namespace(dZ)
    moved = mass_rows @ xp.permute_dims(dZ, (0, 2, 1))
    v = xp.take(dZ, measured, axis=2) / scale_y[:, None, :]
    return xp.sqrt((xp.sum(moved * moved, axis=(1, 2)) / scale_m**2 + xp.sum(v * v, axis=(1, 2))) / (3 * size))


def error_estimate(h, force, dphi, Z, frame, algebraic, inv_real):
    """Hairer's estimate of the local error (B, n), filtered through gamma M - h J: its right
    side ``h F + E (Phi(Y) - Phi(y_n) + Z G^T)``, only ``h F`` on the algebraic rows (mask
    ``algebraic``, (n,))."""
    xp = namespace(Z)
    hf = h[:, None] * force
    rhs = xp.where(algebraic, hf, hf + xp.asarray(E) @ (dphi + Z @ xp.permute_dims(frame, (0, 2, 1))))
    return (inv_real @ rhs[..., None])[..., 0]


def error_norm(error, mass, rows, y, y_new, measured, atol, rtol, scale_m, size):
    """The scaled RMS norm of an error estimate (B, n): its masses ``mass @ error`` on the rows
    ``rows`` over ``scale_m`` (B,) and its measured entries over
    ``atol + rtol max(|y|, |y_new|)``; +inf where it is not finite."""
    xp = namespace(error)
    masses = xp.take((mass @ error[..., None])[..., 0], rows, axis=1)
    y_m, y_new_m = xp.take(y, measured, axis=1), xp.take(y_new, measured, axis=1)
    y_scale = atol[:, None] + rtol[:, None] * xp.maximum(xp.abs(y_m), xp.abs(y_new_m))
    v = xp.take(error, measured, axis=1) / y_scale
    out = xp.sqrt((xp.sum(masses * masses, axis=1) / scale_m**2 + xp.sum(v * v, axis=1)) / size)
    return xp.where(xp.isfinite(out), out, xp.inf)


def stacked_inverse(matrices: np.ndarray) -> np.ndarray:
    """Stacked inverses; a singular matrix's is NaN (its Newton iterations then fail). The
    fallback to one matrix at a time is numpy's (another library signals a singular matrix
    its own way)."""
    try:
        return np.linalg.inv(matrices)
    except np.linalg.LinAlgError:
        out = np.full_like(matrices, np.nan)
        for b, matrix in enumerate(matrices):
            try:
                out[b] = np.linalg.inv(matrix)
            except np.linalg.LinAlgError:
                pass
        return out
