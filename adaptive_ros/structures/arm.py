"""
Any fixed-base serial arm from its robot description: example D's structure for N joints.

From the URDF or MJCF file named in ``parameters.description`` Pinocchio (the ``pin`` wheel)
builds the nominal model the controller knows, and each sample gives

    x = [e; e'] (n = 2N),  e = q - q_r,  F = x (s = 2N),
    w_bar = M_hat(q)^-1 Y(q, q', q_r'')          (d = N),
    input_gain(q) = M_hat(q),  B0 = D0 = [0; I_N],

with Y the joint-torque regressor of the links' inertial parameters (ten a link: m, m c,
the inertia about the joint frame) and, beside it, the joints' viscous friction diag(q')
(``friction``), so that M(q) a + C(q, q') q' + g(q) + F_v q' = Y(q, q', a) pi. With
``regressor: base`` Y is reduced to the identifiable combinations of pi (the base
parameters: a basis of the regressor's row space, found at random states), which removes the
directions no motion can excite.

With tau = M_hat v and the true model equal to the nominal one, e'' = v + w with
w = -M_hat^-1 Y pi = w_bar theta1, theta1 = -pi: the nominal start K_g = [-Kp I, -Kd I],
Phi = -I, theta1 = -pi_hat matches exactly (:meth:`ArmStructure.defaults`; the two-link
structure's formulation, doc/paper.md, example D). Joints not controlled (a gripper's
fingers) are locked at a set position and leave the model. The joints are the description's,
in its order, matched by name to joint_states; the reference gives each one's q_r, q_r' and
q_r'' as ``q<j>_r``, ``q<j>_r_dot``, ``q<j>_r_ddot`` (j = 1..N, the joint_move reference).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

from adaptive_ros.core.matrices import ConfigurationError
from adaptive_ros.core.registry import Parameter
from adaptive_ros.inputs import package_file
from adaptive_ros.structures.regressors import Structure

REGRESSORS = ('full', 'base')


def arm_signals(count: int) -> tuple:
    """Return the reference signals of ``count`` joints: q<j>_r, q<j>_r_dot, q<j>_r_ddot."""
    return tuple(f'q{j}_r{suffix}' for j in range(1, count + 1)
                 for suffix in ('', '_dot', '_ddot'))


def load_description(path: str, name: str = 'structure.description'):
    """
    Return Pinocchio's model of the URDF or MJCF file at ``path`` (by its extension).

    One-line errors: a file not there, one Pinocchio cannot parse, a free-floating base.
    """
    import pinocchio as pin
    found = package_file(path)
    if not found or not os.path.isfile(found):
        raise ConfigurationError(name, 'an existing URDF or MJCF file', path)
    try:
        ET.parse(found)
    except ET.ParseError as exc:
        raise ConfigurationError(name, f'a robot description that parses as XML ({exc})',
                                 found) from None
    with _stderr_captured() as said:
        try:
            if found.endswith(('.xml', '.mjcf')):
                model = pin.buildModelFromMJCF(found)
            else:
                model = pin.buildModelFromUrdf(found)
            failure = None
        except Exception as exc:  # noqa: BLE001 - Pinocchio's own message names the element
            failure = ' '.join((str(exc) + ' ' + said()).split())[:300]
    if failure is not None:
        raise ConfigurationError(name, f'a robot description Pinocchio parses ({failure})',
                                 found) from None
    for j in range(1, model.njoints):
        kind = model.joints[j].shortname()
        if kind in ('JointModelFreeFlyer', 'JointModelSpherical', 'JointModelPlanar'):
            raise ConfigurationError(name, 'a fixed-base serial arm of revolute and prismatic '
                                     f'joints ({model.names[j]} is a {kind[10:]} joint)',
                                     found)
        if model.nqs[j] != 1 or model.nvs[j] != 1:
            raise ConfigurationError(name, 'joints of one position each (revolute, '
                                     f'prismatic): {model.names[j]} is a {kind}', found)
    return model, found


@contextlib.contextmanager
def _stderr_captured():
    """
    Hold what C++ writes to file descriptor 2 (urdfdom's parse errors) for the error message.

    Yields a function that returns it, so that a refusal stays one line.
    """
    with tempfile.TemporaryFile(mode='w+b') as held:
        saved = os.dup(2)
        os.dup2(held.fileno(), 2)
        try:
            yield lambda: (held.seek(0), held.read().decode('utf-8', 'replace'))[1]
        finally:
            os.dup2(saved, 2)
            os.close(saved)


def _link_of(model, joint: int) -> str:
    """Return the name of the link joint ``joint`` moves (its first body frame)."""
    for frame in model.frames:
        if frame.parentJoint == joint and str(frame.type) == 'BODY':
            return frame.name
    return model.names[joint]


class ArmStructure(Structure):
    """Any serial arm from its URDF or MJCF (see the module docstring)."""

    PARAMETERS = {
        'description': Parameter('', "the arm's URDF or MJCF file (relative: from the working "
                                 "directory, this package's share directory or a robot "
                                 "description wheel's, e.g. example-robot-data/robots/...)"),
        'locked_joints': Parameter(None, "joints not controlled (a gripper's fingers), held at "
                                   'locked_positions', 'string_array'),
        'locked_positions': Parameter(None, "the locked joints' positions (zeros if not set)",
                                      'double_array'),
        'friction': Parameter(True, "viscous friction diag(q') beside the inertial parameters "
                              "in Y (its nominal values the description's <dynamics> damping)"),
        'regressor': Parameter('full', "'full': every link's ten inertial parameters; 'base': "
                               'their identifiable combinations only'),
        'poles': Parameter(100.0, 'rad/s: the nominal closed loop a double pole at -poles per '
                           'joint (A_c and K0 when the file does not set them)'),
    }

    def __init__(self, parameters=None):
        super().__init__(parameters)
        import pinocchio as pin
        p = self.params
        if p['regressor'] not in REGRESSORS:
            raise ConfigurationError('structure.regressor', f'one of {list(REGRESSORS)}',
                                     p['regressor'])
        if not p['poles'] > 0.0:
            raise ConfigurationError('structure.poles', 'a number > 0', p['poles'])
        full, self.path = load_description(p['description'])
        model = self._locked(full, p['locked_joints'] or [], p['locked_positions'])
        for j in range(1, model.njoints):
            inertia = model.inertias[j]
            eig = np.linalg.eigvalsh(inertia.inertia)
            if not inertia.mass > 0.0 or eig.min() < -1e-12 * max(1.0, eig.max()):
                raise ConfigurationError('structure.description', 'links of positive mass and '
                                         'positive semi-definite inertia',
                                         f'link {_link_of(model, j)}: '
                                         f'mass {inertia.mass}, inertia eigenvalues '
                                         f'{eig.round(12).tolist()} ({self.path})')
        self.model, self.data = model, model.createData()
        self._pin = pin
        N = model.nv
        self._eye, self._lower = np.eye(N), np.tril_indices(N, -1)
        from scipy.linalg.lapack import dposv
        self._dposv, self._diagonal = dposv, np.diag_indices(N)
        self._links = 10 * (model.njoints - 1)
        self.joint_names = self.command_joints = tuple(model.names[1:])
        self.reference_signals = arm_signals(N)
        self.pi_hat = np.concatenate([model.inertias[j].toDynamicParameters()
                                      for j in range(1, model.njoints)])
        if p['friction']:
            self.pi_hat = np.concatenate([self.pi_hat, np.asarray(model.damping, float)])
        self._Y = np.zeros((N, len(self.pi_hat)))          # evaluate's regressor, reused
        self.basis = self._base_basis() if p['regressor'] == 'base' else None
        self.theta_hat = self.pi_hat if self.basis is None else self.basis.T @ self.pi_hat
        self.n, self.s, self.d, self.m = 2 * N, 2 * N, N, N
        self.p = len(self.theta_hat)
        self.position_errors = N
        self.effort_limits = np.asarray(model.effortLimit, dtype=float)
        self._last = None                    # (positions, M_hat) of the last evaluate
        self._last_batch = None              # (positions, M_hat (N, ...)) of evaluate_batch

    @staticmethod
    def _locked(model, names, positions):
        """Return ``model`` with the joints ``names`` locked at ``positions``."""
        if not names:
            return model
        import pinocchio as pin
        known = list(model.names)
        missing = [n for n in names if n not in known]
        if missing:
            raise ConfigurationError('structure.locked_joints',
                                     f'joints of the description {known[1:]}', missing)
        positions = [0.0] * len(names) if positions is None else list(positions)
        if len(positions) != len(names):
            raise ConfigurationError('structure.locked_positions', f'{len(names)} numbers',
                                     positions)
        q = pin.neutral(model)
        ids = [model.getJointId(n) for n in names]
        for j, value in zip(ids, positions):
            q[model.idx_qs[j]] = value
        return pin.buildReducedModel(model, ids, q)

    def _base_basis(self, samples: int = 40) -> np.ndarray:
        """
        Return an orthonormal basis (P, p) of the regressor's row space: the base parameters.

        Y pi depends on pi only through its projection on this space; found from the stacked
        regressors at random states (seeded: the same basis every time).
        """
        rng = np.random.default_rng(0)
        rows = []
        N = self.model.nv
        for _ in range(samples):       # numpy's generator: Pinocchio's is seeded per process
            rows.append(self._regressor(rng.uniform(-np.pi, np.pi, N), rng.standard_normal(N),
                                        rng.standard_normal(N)))
        _, sv, vt = np.linalg.svd(np.vstack(rows), full_matrices=False)
        rank = int(np.sum(sv > sv[0] * 1e-10))
        return vt[:rank].T

    def _regressor(self, q, v, a) -> np.ndarray:
        """Return Y (N, 10 N [+ N]): M(q) a + C q' + g + F_v q' = Y pi."""
        # (N, 10 N): Pinocchio gives a one-joint arm's as a vector
        Y = self._pin.computeJointTorqueRegressor(self.model, self.data, q, v, a).reshape(
            self.model.nv, -1)
        if self.params['friction']:
            Y = np.hstack([Y, v * self._eye])
        return Y

    def gravity(self, positions) -> np.ndarray:
        """Return the nominal gravity torques g_hat(q) (N,): Y(q, 0, 0) pi_hat."""
        q = np.asarray(positions, dtype=float)
        zero = np.zeros_like(q)
        return self._regressor(q, zero, zero) @ self.pi_hat

    def reference_regressor(self, q, v, v_ref, a_ref) -> np.ndarray:
        """
        Return Y(q, q', q_ref', q_ref'') (N, p) in this structure's parameters (Slotine-Li's).

        Y pi = M(q) q_ref'' + C(q, q') q_ref' + g(q) + F_v q_ref', C of Christoffel symbols.
        C(q, a) b is the symmetric bilinear form B(a, b) with B(v, v) = Y(q, v, 0) pi - g, so
        it is formed from the joint-torque regressor alone (polarisation):
        B(a, b) = [Y(q, a + b, 0) - Y(q, a, 0) - Y(q, b, 0) + Y(q, 0, 0)] pi / 2.
        """
        q, v = np.asarray(q, dtype=float), np.asarray(v, dtype=float)
        v_ref, a_ref = np.asarray(v_ref, dtype=float), np.asarray(a_ref, dtype=float)
        zero = np.zeros_like(q)
        rnea = self._pin.computeJointTorqueRegressor
        m, d = self.model, self.data
        Y = (rnea(m, d, q, zero, a_ref).copy() + 0.5 * (
            rnea(m, d, q, v + v_ref, zero) - rnea(m, d, q, v, zero)
            - rnea(m, d, q, v_ref, zero) + rnea(m, d, q, zero, zero))).reshape(m.nv, -1)
        if self.params['friction']:
            Y = np.hstack([Y, v_ref * self._eye])
        return Y if self.basis is None else Y @ self.basis

    def inertia(self, q) -> np.ndarray:
        """Return the nominal M_hat(q) (N, N), symmetric."""
        M = np.array(self._pin.crba(self.model, self.data, q))   # its upper triangle
        M[self._lower] = M.T[self._lower]
        return M

    def joint_inertias(self, samples: int = 200) -> np.ndarray:
        """
        Return each joint's mean inertia M_hat_jj over its range (N,), kg m^2 (or kg).

        At configurations drawn uniformly within the description's position limits (+-pi
        where it gives none); seeded: the same values every time.
        """
        rng = np.random.default_rng(0)
        low, high = self.model.lowerPositionLimit.copy(), self.model.upperPositionLimit.copy()
        open_ = ~(np.isfinite(low) & np.isfinite(high) & (high > low))
        low[open_], high[open_] = -np.pi, np.pi
        return np.mean([np.diag(self.inertia(rng.uniform(low, high)))
                        for _ in range(samples)], axis=0)

    def defaults(self) -> dict:
        """
        Return the nominal start and what a file may leave out for this arm.

        A_c = [[0, I], [-p^2 I, -2 p I]] (a double pole at -p, p = ``poles``), B0 = D0 = [0; I],
        K0 = K_g = [-p^2 I, -2 p I], Phi0 = -I, theta1_0 = -pi_hat (in the regressor's
        parameters), R = diag(p^2 W, W) with W = :meth:`joint_inertias`, and the effort
        limits the description gives its joints: each row-major, as the file would give it.

        R weighs each joint's error in V_s = x^T P x (25) by its inertia: P then is W times
        the one-joint solution, B0^T V_s'^T = 2 W (P_12 e + P_22 e') and (8) adapts with
        w_bar^T W ~ Y^T M_hat^-1 W, like rates for every joint. With R = I the wrist's small
        inertia (large rows of M_hat^-1 Y) made its loop the fastest: at 1 kHz a gain that
        helped the shoulder drove the wrist unstable (doc/arms.md gives the figures).
        """
        N, p = self.model.nv, self.params['poles']
        eye, zero = np.eye(N), np.zeros((N, N))
        K_g = np.hstack([-p * p * eye, -2.0 * p * eye])
        W = np.diag(self.joint_inertias())
        return {'A_c': np.block([[zero, eye], [K_g]]).ravel().tolist(),
                'R': np.block([[p * p * W, zero], [zero, W]]).ravel().tolist(),
                'B0': np.vstack([zero, eye]).ravel().tolist(),
                'D0': np.vstack([zero, eye]).ravel().tolist(),
                'K0': K_g.ravel().tolist(), 'Phi0': (-eye).ravel().tolist(),
                'theta1_0': (-self.theta_hat).tolist(),
                'effort_limit': self.effort_limits.tolist()}

    def evaluate(self, t, positions, velocities, reference):
        q = np.asarray(positions, dtype=float)
        v = np.asarray(velocities, dtype=float)
        r = np.asarray(reference, dtype=float).reshape(-1, 3)
        x = np.concatenate([q - r[:, 0], v - r[:, 1]])
        M = self.inertia(q)
        Y = self._Y                       # [joint-torque regressor, diag(q')]: its zeros kept
        pin = self._pin
        Y[:, :self._links] = pin.computeJointTorqueRegressor(self.model, self.data, q, v,
                                                             r[:, 2])
        if self.params['friction']:
            Y[:, self._links:][self._diagonal] = v
        if self.basis is not None:
            Y = Y @ self.basis
        self._last = (positions, M)
        return x, x.copy(), self._w_bar(M, Y)

    def _w_bar(self, M, Y) -> np.ndarray:
        """
        Return w_bar = M_hat^-1 Y by Cholesky.

        LAPACK dposv: a third of numpy's solve here, its checks and copies being most of a
        6 x 6 solve's cost.
        """
        _, w_bar, info = self._dposv(M, Y, lower=0)
        if info != 0:                    # not positive definite (a bad description)
            w_bar = np.linalg.solve(M, Y)
        return w_bar

    def input_gain(self, positions):
        if self._last is not None and self._last[0] is positions:
            return self._last[1]
        return self.inertia(np.asarray(positions, dtype=float))

    def evaluate_batch(self, t, positions, velocities, reference):
        """
        Return :meth:`evaluate` of N trials: X (N, n), F (N, s), W_bar (N, d, p), bit for bit.

        Pinocchio's calls run per trial (it has no batched regressor); everything around them
        runs once for the batch. M_hat of each trial is kept for :meth:`input_gain_batch`.
        """
        q = np.ascontiguousarray(positions, dtype=float)
        v = np.ascontiguousarray(velocities, dtype=float)
        r = np.asarray(reference, dtype=float).reshape(-1, 3)
        N, nj = q.shape
        X = np.concatenate([q - r[:, 0], v - r[:, 1]], axis=1)
        pin, model, data = self._pin, self.model, self.data
        M = np.empty((N, nj, nj))
        Y = np.zeros((N, nj, len(self.pi_hat)))
        a = r[:, 2].copy()
        crba, regressor = pin.crba, pin.computeJointTorqueRegressor
        for i in range(N):
            M[i] = crba(model, data, q[i])                  # its upper triangle
            Y[i, :, :self._links] = regressor(model, data, q[i], v[i], a)
        M[:, self._lower[0], self._lower[1]] = M[:, self._lower[1], self._lower[0]]
        if self.params['friction']:
            Y[:, self._diagonal[0], self._links + self._diagonal[1]] = v
        if self.basis is not None:
            Y = Y @ self.basis
        W = np.empty_like(Y)
        for i in range(N):                       # evaluate's solve, trial by trial: its bits
            W[i] = self._w_bar(M[i], Y[i])
        self._last_batch = (positions, M)
        return X, X.copy(), W

    def input_gain_batch(self, positions):
        last = self._last_batch
        if last is not None and last[0] is positions:
            return last[1]
        return np.array([self.inertia(np.asarray(p, dtype=float)) for p in positions])
