"""Closed-form inverse kinematics for a spherical-wrist 6R arm on a Cartesian gantry.

The arm's six revolute joints must follow the usual industrial layout (ABB,
KUKA and the ROS-Industrial URDFs): J1 about z, J2 and J3 about y, J4 about x,
J5 about y, J6 about x, joint origins without rotation, every offset in the
arm's x–z plane, J4/J5/J6 axes meeting at the wrist centre. The parameters are
read from the model, so any URDF with that layout works; anything else raises
:class:`~robarch.errors.InputError` when :class:`Kinematics` is built.

Every IK call returns all eight branches, identified by ``branch`` bits:
bit 0 shoulder (J1 facing the wrist centre or turned half a turn), bit 1 elbow
(up / down), bit 2 wrist (J5 positive / negative). Joint values are canonical
(J1, J4, J6 in [-π, π]); :func:`nearest_equivalent` moves a solution by whole
turns towards a seed where the joint limits allow (J4, J6: ±400°).

Units: mm and rad. Targets are flange poses (the model's ``flange`` link) in
the world frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robarch.errors import InputError, Problem
from robarch.geometry.robot import RobotModel
from robarch.geometry.transforms import inverse

N_BRANCHES = 8
#: largest angle (rad) between a URDF joint axis and the canonical layout's axis still solved in closed form
#: (then polished on the exact model): ROS-Industrial URDFs round pi/2 to 1.57076 (3.6e-5 rad off)
AXIS_TOLERANCE = 1e-3
#: largest distance (mm) between the wrist axes, or of the wrist centre from the arm's plane, taken as spherical
WRIST_TOLERANCE_MM = 0.5
#: polishing: iterations, and the flange error (mm; rad) at which a solution counts as exact
POLISH_ITERATIONS = 12
#: approximate models: |cos(elbow)| up to 1 + this is tried (and polished) at the edge of the reach
REACH_SLACK = 1e-3
POLISH_TOLERANCE = 1e-9


@dataclass(frozen=True, slots=True, eq=False)
class IKSolutions:
    """Valid IK solutions of one target: ``q`` (K, dof) full configurations and their branch ids."""

    q: np.ndarray
    branch: np.ndarray

    def __len__(self) -> int:
        return int(self.q.shape[0])


@dataclass(frozen=True, slots=True, eq=False)
class Kinematics:
    """FK/IK for one :class:`RobotModel` with a spherical-wrist arm (and optional gantry)."""

    model: RobotModel
    arm_joints: tuple[int, ...]  # q indices of J1..J6
    gantry_joints: tuple[int, ...]  # q indices of the prismatic joints before the arm
    base_link: int  # link index of J1's parent frame
    flange_link: int
    T_base_j1: np.ndarray  # joint_1 origin in the base frame
    shoulder: tuple[float, float]  # J2 position in the J1 frame (x, z)
    upper_arm: tuple[float, float]  # |J2→J3|, its angle in the x–z plane at q=0
    forearm: tuple[float, float]  # |J3→wrist centre|, its angle at q=0
    wrist_to_6: float  # wrist centre to link_6 origin along link_6 x
    T6_flange: np.ndarray  # flange in the link_6 frame
    base_offset: np.ndarray  # base position at gantry q = 0 (world, mm)
    base_jacobian: np.ndarray  # d(base position)/d(gantry q), (3, G)
    base_rotation: np.ndarray  # base orientation (gantry is translational)
    interface_in_flange: np.ndarray | None = None  # the model's tool_interface frame in the flange frame
    #: URDF joint value = sign × canonical angle, per arm joint
    signs: np.ndarray = field(default_factory=lambda: np.ones(6))
    #: the model has the canonical layout exactly (no polishing of the closed form's answers)
    exact: bool = True

    @staticmethod
    def from_model(model: RobotModel) -> "Kinematics":
        """Read the arm's parameters from the model's joint frames (any URDF convention).

        The joint axes and positions are measured with the arm at zero (gantry
        at 0, clipped to its limits) in the frame of J1's parent link. From them
        comes the **canonical frame** (origin on J1, z along J1, x from J1
        towards the wrist centre) in which the arm has the usual layout: axes
        z, y, y, x, y, x up to sign, J2–J3 offsets and the wrist centre in the
        x–z plane, J4/J5/J6 meeting at the wrist centre. URDF joint values are
        ``signs × canonical angles``, so a URDF whose frames are rotated (the
        ROS-Industrial ABB models: J6 about its own z) or whose axes point the
        other way solves with the same closed form. Axes within
        :data:`AXIS_TOLERANCE` of that layout (and a wrist within
        :data:`WRIST_TOLERANCE_MM` of spherical) are accepted as such; the closed
        form's answers are then polished on the model's exact kinematics
        (:meth:`_polish`), so FK of every returned solution is the target.
        """
        rev = [i for i in range(model.dof) if not model.joint_prismatic[i]]
        if len(rev) < 6:
            raise InputError([Problem(model.source, f"expected a 6-axis arm, found {len(rev)} revolute joints")])
        arm = tuple(rev[-6:])
        lk = [int(np.flatnonzero(model.link_joint == j)[0]) for j in arm]
        names = [model.joint_names[j] for j in arm]
        for n in range(1, 6):
            if model.link_parent[lk[n]] != lk[n - 1] and not _fixed_path(model, lk[n - 1], lk[n]):
                raise InputError([Problem(f"{model.source}: {names[n]}", "expected the six arm joints in one serial chain")])
        gantry = tuple(j for j in range(model.dof) if j not in arm)
        base_link = int(model.link_parent[lk[0]])
        q0 = np.zeros(model.dof)
        q0[list(gantry)] = np.clip(0.0, model.lower[list(gantry)], model.upper[list(gantry)]) if gantry else 0.0
        F = model.fk(q0)
        Tb = F[base_link]
        to_base = inverse(Tb)
        W = np.array([_unit(to_base[:3, :3] @ F[i][:3, :3] @ model.link_axis[i]) for i in lk])
        P = np.array([(to_base @ F[i])[:3, 3] for i in lk])
        wc = _closest_point(P[3], W[3], P[4], W[4])
        z = W[0]
        r = wc - P[0]
        r = r - (r @ z) * z
        if np.linalg.norm(r) < 1.0:  # wrist centre on the J1 axis at zero: face along J4 instead
            r = W[3] - (W[3] @ z) * z
        if np.linalg.norm(r) < 1e-9:
            raise InputError([Problem(f"{model.source}: {names[3]}", "expected the arm to reach out from the J1 axis at zero (no canonical x direction)")])
        x = _unit(r)
        y = np.cross(z, x)
        T_C = np.eye(4)
        T_C[:3, 0], T_C[:3, 1], T_C[:3, 2], T_C[:3, 3] = x, y, z, P[0]
        ideal = (z, y, y, x, y, x)
        labels = ("z", "y", "y", "x", "y", "x")
        problems = []
        signs = np.ones(6)
        worst = 0.0
        for n in range(6):
            c = float(W[n] @ ideal[n])
            signs[n] = 1.0 if c >= 0 else -1.0
            dev = float(np.arccos(min(1.0, abs(c))))
            worst = max(worst, dev)
            if dev > AXIS_TOLERANCE:
                problems.append(Problem(f"{model.source}: {names[n]}",
                                        f"expected the axis along ±{labels[n]} of the arm's canonical frame (spherical-wrist "
                                        f"6R layout), found it {np.degrees(dev):.3f} deg off"))
        if problems:
            raise InputError(problems)
        from_C = inverse(T_C)
        Pc = (from_C[:3, :3] @ P.T).T + from_C[:3, 3]
        wcc = from_C[:3, :3] @ wc + from_C[:3, 3]
        Wc = (from_C[:3, :3] @ W.T).T
        gaps = [_line_distance(wcc, Pc[n], Wc[n]) for n in (3, 4, 5)]
        lateral = abs(float(wcc[1]))
        if max(gaps) > WRIST_TOLERANCE_MM or lateral > WRIST_TOLERANCE_MM:
            what = f"J4/J5/J6 axes {max(gaps):.4f} mm apart" if max(gaps) > WRIST_TOLERANCE_MM else f"a lateral offset of {lateral:.4f} mm"
            raise InputError([Problem(f"{model.source}: {names[3]}-{names[5]}",
                                      f"expected a spherical wrist in the arm's x-z plane, found {what}")])
        sh = Pc[1][[0, 2]]
        v2 = Pc[2][[0, 2]] - sh
        v3 = wcc[[0, 2]] - Pc[2][[0, 2]]
        wrist_to_6 = float((Pc[5] - wcc)[0])
        T_C6 = np.eye(4)
        T_C6[:3, 3] = wcc + np.array([wrist_to_6, 0.0, 0.0])
        flange = model.link_index(model.flange)
        T6f = inverse(T_C6) @ from_C @ to_base @ F[flange]
        J = np.zeros((3, len(gantry)))
        for k, g in enumerate(gantry):
            q1 = q0.copy()
            q1[g] += 1.0
            J[:, k] = model.fk(q1)[base_link][:3, 3] - Tb[:3, 3]
        base_offset = Tb[:3, 3] - J @ q0[list(gantry)] if gantry else Tb[:3, 3]
        Ti = model.fk(np.clip(np.zeros(model.dof), model.lower, model.upper))
        interface = inverse(Ti[flange]) @ Ti[model.link_index(model.tool_interface)]
        exact = worst < 1e-12 and max(gaps) < 1e-9 and lateral < 1e-9
        return Kinematics(
            model=model,
            arm_joints=arm,
            gantry_joints=gantry,
            base_link=base_link,
            flange_link=flange,
            T_base_j1=T_C,
            shoulder=(float(sh[0]), float(sh[1])),
            upper_arm=(float(np.hypot(*v2)), float(np.arctan2(v2[1], v2[0]))),
            forearm=(float(np.hypot(*v3)), float(np.arctan2(v3[1], v3[0]))),
            wrist_to_6=wrist_to_6,
            T6_flange=T6f,
            base_offset=base_offset,
            base_jacobian=J,
            base_rotation=Tb[:3, :3].copy(),
            interface_in_flange=interface,
            signs=signs,
            exact=exact,
        )

    # -- frames
    @property
    def reach(self) -> float:
        """Largest shoulder-to-wrist-centre distance (mm)."""
        return self.upper_arm[0] + self.forearm[0]

    @property
    def lift_joints(self) -> tuple[tuple[int, float], ...]:
        """The gantry's vertical axes: (q index, +1.0 or -1.0, the sign of a value change that raises the arm
        base), for the gantry joints whose world displacement is mostly vertical. A URDF's own convention
        decides the sign: robarch's gantry_z rises with its value, the RFL's ``robotNN_joint_EA_Z`` (axis
        -z, limits -4.915 .. -1.005 m) with a decreasing one."""
        out = []
        for k, j in enumerate(self.gantry_joints):
            d = self.base_jacobian[:, k]
            n = float(np.linalg.norm(d))
            if n > 0.0 and abs(float(d[2])) > 0.9 * n:
                out.append((j, 1.0 if d[2] > 0 else -1.0))
        return tuple(out)

    def base_pose(self, gantry_q: np.ndarray) -> np.ndarray:
        """Arm base poses (N, 4, 4) for gantry values (N, G)."""
        g = np.atleast_2d(np.asarray(gantry_q, dtype=float))
        T = np.tile(np.eye(4), (g.shape[0], 1, 1))
        T[:, :3, :3] = self.base_rotation
        T[:, :3, 3] = self.base_offset + g @ self.base_jacobian.T if self.gantry_joints else self.base_offset
        return T

    def gantry_for_base(self, base_xyz: np.ndarray) -> np.ndarray:
        """Gantry values putting the arm base at ``base_xyz`` (N, 3) (least squares)."""
        b = np.atleast_2d(np.asarray(base_xyz, dtype=float)) - self.base_offset
        sol, *_ = np.linalg.lstsq(self.base_jacobian, b.T, rcond=None)
        return sol.T

    def flange_pose(self, q: np.ndarray) -> np.ndarray:
        return self.model.fk(q)[..., self.flange_link, :, :]

    def wrist_centre(self, target: np.ndarray) -> np.ndarray:
        """World wrist-centre positions (..., 3) of flange poses (..., 4, 4)."""
        T6 = target @ inverse(self.T6_flange)
        return T6[..., :3, 3] - self.wrist_to_6 * T6[..., :3, 0]

    # -- IK
    def ik_arm(self, targets: np.ndarray, base_poses: np.ndarray, *, seed: np.ndarray | None = None):
        """All branches for N targets: returns ``q6`` (N, 8, 6) and ``valid`` (N, 8).

        ``targets`` and ``base_poses`` are (N, 4, 4) world poses of the flange and
        the arm base. Invalid entries (out of reach or out of limits) hold NaN-free
        placeholders and ``valid`` False. With ``seed`` (N, 6), J1/J4/J6 are moved by
        whole turns towards it within the limits.
        """
        tgt = np.asarray(targets, dtype=float).reshape(-1, 4, 4)
        bp = np.asarray(base_poses, dtype=float).reshape(-1, 4, 4)
        n = tgt.shape[0]
        Tj = inverse(bp @ self.T_base_j1) @ tgt  # flange in the J1 frame
        T6 = Tj @ inverse(self.T6_flange)
        R6 = T6[:, :3, :3]
        wc = T6[:, :3, 3] - self.wrist_to_6 * R6[:, :, 0]
        a1, d1 = self.shoulder
        L2, b2 = self.upper_arm
        L3, b3 = self.forearm
        q = np.zeros((n, N_BRANCHES, 6))
        ok = np.ones((n, N_BRANCHES), dtype=bool)
        phi = np.arctan2(wc[:, 1], wc[:, 0])
        rxy = np.hypot(wc[:, 0], wc[:, 1])
        for br in range(N_BRANCHES):
            sh, el, wr = br & 1, (br >> 1) & 1, (br >> 2) & 1
            t1 = phi + (np.pi if sh else 0.0)
            xr = rxy if not sh else -rxy
            dx, dz = xr - a1, wc[:, 2] - d1
            c = (dx * dx + dz * dz - L2 * L2 - L3 * L3) / (2 * L2 * L3)
            # an approximate model's reach boundary differs slightly from the exact one: let polishing decide there
            reach = np.abs(c) <= (1.0 if self.exact else 1.0 + REACH_SLACK)
            mag = np.arccos(np.clip(c, -1.0, 1.0))
            if not self.exact:  # just past the reach edge: start both elbows off the stretched pose, one each side
                mag = np.where(c > 1.0, 1e-2, np.where(c < -1.0, np.pi - 1e-2, mag))
            delta = mag * (1.0 if el == 0 else -1.0)
            al2 = np.arctan2(dz, dx) - np.arctan2(L3 * np.sin(delta), L2 + L3 * np.cos(delta))
            t2 = b2 - al2
            t3 = b3 - (al2 + delta) - t2
            # wrist: R36 = (Rz(t1) Ry(t2+t3))^T R6 = Rx(t4) Ry(t5) Rx(t6)
            s23 = t2 + t3
            c1, s1 = np.cos(t1), np.sin(t1)
            c23, sn23 = np.cos(s23), np.sin(s23)
            R03 = np.zeros((n, 3, 3))
            R03[:, 0, 0], R03[:, 0, 1], R03[:, 0, 2] = c1 * c23, -s1, c1 * sn23
            R03[:, 1, 0], R03[:, 1, 1], R03[:, 1, 2] = s1 * c23, c1, s1 * sn23
            R03[:, 2, 0], R03[:, 2, 1], R03[:, 2, 2] = -sn23, 0.0, c23
            M = np.einsum("nji,njk->nik", R03, R6)
            c5 = np.clip(M[:, 0, 0], -1.0, 1.0)
            s5 = np.sqrt(np.maximum(0.0, 1.0 - c5 * c5)) * (1.0 if wr == 0 else -1.0)
            t5 = np.arctan2(s5, c5)
            sing = np.abs(s5) < 1e-9
            ss = np.where(sing, 1.0, s5)
            t4 = np.arctan2(M[:, 1, 0] / ss, -M[:, 2, 0] / ss)
            t6 = np.arctan2(M[:, 0, 1] / ss, M[:, 0, 2] / ss)
            # singular wrist: J4 and J6 coaxial; put everything on J6 (J4 = 0)
            t4 = np.where(sing, 0.0, t4)
            t6 = np.where(sing, np.arctan2(M[:, 2, 1], M[:, 1, 1]) * np.sign(c5 + 1e-300), t6)
            q[:, br] = np.stack([t1, t2, t3, t4, t5, t6], axis=1)
            ok[:, br] = reach
        q = _wrap(q * self.signs)
        if not self.exact:
            q, ok = self._polish(Tj, q, ok)
        lo = self.model.lower[list(self.arm_joints)]
        hi = self.model.upper[list(self.arm_joints)]
        if seed is not None:
            q = nearest_equivalent(q, np.asarray(seed, dtype=float).reshape(n, 1, 6), lo, hi)
        ok &= np.all((q >= lo - 1e-9) & (q <= hi + 1e-9), axis=-1)
        return q, ok

    def _arm_flange(self, q6: np.ndarray) -> np.ndarray:
        """Flange poses (M, 4, 4) in the canonical J1 frame for arm values (M, 6), from the model's own FK."""
        q = np.zeros((q6.shape[0], self.model.dof))
        if self.gantry_joints:
            g = np.clip(0.0, self.model.lower[list(self.gantry_joints)], self.model.upper[list(self.gantry_joints)])
            q[:, list(self.gantry_joints)] = g
        q[:, list(self.arm_joints)] = q6
        F = self.model.fk(q)
        return inverse(self.T_base_j1) @ inverse(F[:, self.base_link]) @ F[:, self.flange_link]

    def _polish(self, Tj: np.ndarray, q: np.ndarray, ok: np.ndarray):
        """Newton steps on the model's exact FK from the closed form's answers (models within the tolerances).

        ``Tj`` (N, 4, 4) are the targets in the canonical J1 frame; solutions that do
        not converge to :data:`POLISH_TOLERANCE` become invalid.
        """
        idx = np.argwhere(ok)
        if len(idx) == 0:
            return q, ok
        x = q[idx[:, 0], idx[:, 1]].copy()
        T = Tj[idx[:, 0]]
        eps = 1e-7
        active = np.arange(len(x))
        for _ in range(POLISH_ITERATIONS):
            F0 = self._arm_flange(x[active])
            err = _pose_error(T[active], F0)
            moving = ~np.all(np.abs(err) < POLISH_TOLERANCE, axis=1)
            active, err, F0 = active[moving], err[moving], F0[moving]
            if len(active) == 0:
                break
            xa = x[active]
            J = np.zeros((len(active), 6, 6))
            for k in range(6):
                xk = xa.copy()
                xk[:, k] += eps
                J[:, :, k] = _pose_error(self._arm_flange(xk), F0) / eps
            # damped least squares on mm and mm-at-1-m (rotation × 1000): well-behaved at the elbow and wrist
            # singularities, where the closed form of an approximate model starts closest to the boundary
            w = np.array([1.0, 1.0, 1.0, 1000.0, 1000.0, 1000.0])
            Jw, ew = J * w[None, :, None], err * w[None]
            JJt = np.einsum("mik,mjk->mij", Jw, Jw) + (1e-6 * np.eye(6))[None]
            dx = np.einsum("mki,mk->mi", Jw, np.linalg.solve(JJt, ew[..., None])[..., 0])
            step = np.abs(dx).max(axis=1, keepdims=True)
            x[active] = xa + dx * np.minimum(1.0, 0.2 / np.maximum(step, 1e-300))
        err = _pose_error(T, self._arm_flange(x))
        good = np.all(np.abs(err[:, :3]) < 1e-6, axis=1) & np.all(np.abs(err[:, 3:]) < 1e-9, axis=1)
        q = q.copy()
        q[idx[:, 0], idx[:, 1]] = _wrap(x)
        ok = ok.copy()
        ok[idx[:, 0], idx[:, 1]] = good
        return q, ok

    def ik(self, target: np.ndarray, gantry_q, *, seed: np.ndarray | None = None) -> IKSolutions:
        """All valid branches for one flange ``target`` with the gantry at ``gantry_q``."""
        g = np.asarray(gantry_q, dtype=float).reshape(1, -1) if self.gantry_joints else np.zeros((1, 0))
        s6 = None if seed is None else np.asarray(seed, dtype=float)[list(self.arm_joints)].reshape(1, 6)
        q6, ok = self.ik_arm(np.asarray(target)[None], self.base_pose(g), seed=s6)
        idx = np.flatnonzero(ok[0])
        q = np.zeros((len(idx), self.model.dof))
        if self.gantry_joints:
            q[:, list(self.gantry_joints)] = g[0]
        q[:, list(self.arm_joints)] = q6[0, idx]
        return IKSolutions(q, idx)

    def full_q(self, gantry_q: np.ndarray, q6: np.ndarray) -> np.ndarray:
        """Assemble full configurations (..., dof) from gantry (..., G) and arm (..., 6) values."""
        q6 = np.asarray(q6, dtype=float)
        out = np.zeros(q6.shape[:-1] + (self.model.dof,))
        out[..., list(self.arm_joints)] = q6
        if self.gantry_joints:
            out[..., list(self.gantry_joints)] = gantry_q
        return out

    def sample_gantry(
        self,
        target: np.ndarray,
        rng: np.random.Generator,
        n: int,
        *,
        rho: tuple[float, float] = (0.35, 0.92),
        elevation_deg: tuple[float, float] = (-30.0, 75.0),
        oversample: int = 8,
    ) -> np.ndarray:
        """Gantry values (≤ n, G) that put ``target``'s wrist centre within the arm's reach.

        Samples the wrist centre's position relative to the shoulder: distance
        ``rho`` × reach, elevation below the shoulder plane (base frame) and
        azimuth uniformly; converts to an arm-base position and the gantry values
        that realise it; drops samples outside the gantry limits and draws again
        (up to ``oversample`` rounds) until ``n`` remain. Deterministic for a
        given ``rng`` state.
        """
        if not self.gantry_joints:
            return np.zeros((1, 0))
        wc = self.wrist_centre(np.asarray(target, dtype=float))
        a1, d1 = self.shoulder
        gl = self.model.lower[list(self.gantry_joints)]
        gu = self.model.upper[list(self.gantry_joints)]
        out = np.zeros((0, len(self.gantry_joints)))
        for _ in range(oversample):
            g = self._gantry_draw(wc, rng, n, rho, elevation_deg)
            out = np.concatenate([out, g[np.all((g >= gl) & (g <= gu), axis=1)]])
            if out.shape[0] >= n:
                break
        return out[:n]

    def _gantry_draw(self, wc, rng, n, rho, elevation_deg):
        a1, d1 = self.shoulder
        lo_r = max(rho[0] * self.reach, abs(self.upper_arm[0] - self.forearm[0]) + 1.0)
        d = rng.uniform(lo_r, rho[1] * self.reach, n)
        el = np.radians(rng.uniform(elevation_deg[0], elevation_deg[1], n))
        az = rng.uniform(-np.pi, np.pi, n)
        r = a1 + d * np.cos(el)
        h = d1 + d * np.sin(el)
        local = np.stack([r * np.cos(az), r * np.sin(az), h], axis=1)  # wrist centre in the J1 frame
        Rb = self.base_rotation @ self.T_base_j1[:3, :3]
        tb = self.base_rotation @ self.T_base_j1[:3, 3]
        base_xyz = wc[None] - local @ Rb.T - tb[None]
        return self.gantry_for_base(base_xyz)


def _unit(v: np.ndarray) -> np.ndarray:
    return np.asarray(v, dtype=float) / np.linalg.norm(v)


def _closest_point(p1, d1, p2, d2) -> np.ndarray:
    """Midpoint of the shortest segment between lines p1 + s d1 and p2 + t d2 (unit directions)."""
    w = p1 - p2
    b = d1 @ d2
    den = 1.0 - b * b
    if den < 1e-12:  # parallel: the foot of p2 on line 1
        return p1 + ((p2 - p1) @ d1) * d1
    s = (b * (d2 @ w) - (d1 @ w)) / den
    t = ((d2 @ w) - b * (d1 @ w)) / den
    return 0.5 * ((p1 + s * d1) + (p2 + t * d2))


def _line_distance(p, a, d) -> float:
    v = p - a
    return float(np.linalg.norm(v - (v @ d) * d))


def _pose_error(target: np.ndarray, T: np.ndarray) -> np.ndarray:
    """(M, 6): position error (mm) and rotation error (rotation vector, rad) of poses ``T`` against ``target``."""
    dp = target[:, :3, 3] - T[:, :3, 3]
    R = np.einsum("mji,mjk->mik", T[:, :3, :3], target[:, :3, :3])  # T^T target
    w = np.stack([R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]], axis=1) * 0.5
    # in the world (canonical) frame
    w = np.einsum("mij,mj->mi", T[:, :3, :3], w)
    return np.concatenate([dp, w], axis=1)


def _fixed_path(model: RobotModel, a: int, b: int) -> bool:
    """True when link ``b`` hangs from link ``a`` through fixed joints only."""
    i = int(model.link_parent[b])
    while i >= 0 and i != a:
        if model.link_joint[i] >= 0:
            return False
        i = int(model.link_parent[i])
    return i == a


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def nearest_equivalent(q: np.ndarray, seed: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Shift revolute values by whole turns towards ``seed``, staying within [lo, hi] when possible."""
    k = np.round((seed - q) / (2 * np.pi))
    cand = q + 2 * np.pi * k
    inside = (cand >= lo - 1e-9) & (cand <= hi + 1e-9)
    return np.where(inside, cand, q)
