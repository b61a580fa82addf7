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

from dataclasses import dataclass

import numpy as np

from robarch.errors import InputError, Problem
from robarch.geometry.robot import RobotModel
from robarch.geometry.transforms import inverse

N_BRANCHES = 8
_AXES = ((0, 0, 1), (0, 1, 0), (0, 1, 0), (1, 0, 0), (0, 1, 0), (1, 0, 0))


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

    @staticmethod
    def from_model(model: RobotModel) -> "Kinematics":
        rev = [i for i in range(model.dof) if not model.joint_prismatic[i]]
        if len(rev) < 6:
            raise InputError([Problem(model.source, f"expected a 6-axis arm, found {len(rev)} revolute joints")])
        arm = tuple(rev[-6:])
        lk = [int(np.flatnonzero(model.link_joint == j)[0]) for j in arm]
        problems = []
        for n, (i, ax) in enumerate(zip(lk, _AXES)):
            if not np.allclose(model.link_axis[i], ax, atol=1e-9):
                problems.append(Problem(f"{model.source}: {model.joint_names[arm[n]]}", f"expected axis {ax}, found {model.link_axis[i].round(6).tolist()}"))
            if n > 0 and not np.allclose(model.link_origin[i][:3, :3], np.eye(3), atol=1e-9):
                problems.append(Problem(f"{model.source}: {model.joint_names[arm[n]]}", "expected a joint origin without rotation"))
            if n > 0 and model.link_parent[i] != lk[n - 1]:
                problems.append(Problem(f"{model.source}: {model.joint_names[arm[n]]}", "expected the six arm joints in one serial chain"))
        if problems:
            raise InputError(problems)
        o = [model.link_origin[i][:3, 3] for i in lk]
        if abs(o[1][1]) > 1e-6 or abs(o[2][1]) > 1e-6 or abs(o[3][1]) > 1e-6 or np.linalg.norm(o[4][1:]) > 1e-6 or np.linalg.norm(o[5][1:]) > 1e-6:
            raise InputError([Problem(model.source, "expected a spherical wrist with offsets in the arm's x-z plane only")])
        v2 = o[2]
        v3 = o[3] + o[4]
        gantry = tuple(j for j in range(model.dof) if j not in arm)
        base_link = int(model.link_parent[lk[0]])
        q0 = np.zeros(model.dof)
        q0[list(gantry)] = np.clip(0.0, model.lower[list(gantry)], model.upper[list(gantry)]) if gantry else 0.0
        Tb = model.fk(q0)[base_link]
        J = np.zeros((3, len(gantry)))
        for k, g in enumerate(gantry):
            q1 = q0.copy()
            q1[g] += 1.0
            J[:, k] = model.fk(q1)[base_link][:3, 3] - Tb[:3, 3]
        base_offset = Tb[:3, 3] - J @ q0[list(gantry)] if gantry else Tb[:3, 3]
        flange = model.link_index(model.flange)
        q6 = model.fk(q0)
        T6f = inverse(q6[lk[5]]) @ q6[flange]
        Ti = model.fk(np.clip(np.zeros(model.dof), model.lower, model.upper))
        interface = inverse(Ti[flange]) @ Ti[model.link_index(model.tool_interface)]
        return Kinematics(
            model=model,
            arm_joints=arm,
            gantry_joints=gantry,
            base_link=base_link,
            flange_link=flange,
            T_base_j1=model.link_origin[lk[0]].copy(),
            shoulder=(float(o[1][0]), float(o[1][2])),
            upper_arm=(float(np.hypot(v2[0], v2[2])), float(np.arctan2(v2[2], v2[0]))),
            forearm=(float(np.hypot(v3[0], v3[2])), float(np.arctan2(v3[2], v3[0]))),
            wrist_to_6=float(o[5][0]),
            T6_flange=T6f,
            base_offset=base_offset,
            base_jacobian=J,
            base_rotation=Tb[:3, :3].copy(),
            interface_in_flange=interface,
        )

    # -- frames
    @property
    def reach(self) -> float:
        """Largest shoulder-to-wrist-centre distance (mm)."""
        return self.upper_arm[0] + self.forearm[0]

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
            reach = np.abs(c) <= 1.0
            delta = np.arccos(np.clip(c, -1.0, 1.0)) * (1.0 if el == 0 else -1.0)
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
        q = _wrap(q)
        lo = self.model.lower[list(self.arm_joints)]
        hi = self.model.upper[list(self.arm_joints)]
        if seed is not None:
            q = nearest_equivalent(q, np.asarray(seed, dtype=float).reshape(n, 1, 6), lo, hi)
        ok &= np.all((q >= lo - 1e-9) & (q <= hi + 1e-9), axis=-1)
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


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def nearest_equivalent(q: np.ndarray, seed: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Shift revolute values by whole turns towards ``seed``, staying within [lo, hi] when possible."""
    k = np.round((seed - q) / (2 * np.pi))
    cand = q + 2 * np.pi * k
    inside = (cand >= lo - 1e-9) & (cand <= hi + 1e-9)
    return np.where(inside, cand, q)
