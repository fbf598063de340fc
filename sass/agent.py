"""Agents and populations: who is lifting, and how strong they are in a posture.

An :class:`Agent` is a population first: every scaling parameter (sex, percentiles, age group,
handedness, fatigue, multipliers) is an array over the leading batch axis, and a single person
is a population of shape ``()``. One :meth:`Agent.tau_max` call evaluates every member, each in
its own posture, with no Python loop over members.

What the percentiles scale
--------------------------
``stature_pct`` sets stature (normal) and body mass (log-normal), each at the same percentile of
its sex (ANSUR II), hence every segment length, mass and inertia. ``strength_pct`` places the
agent's *absolute* τmax of every muscle group at that percentile of the absolute τmax of its sex
and age group, over the population's spread of body size and normalised strength: for a curve
the normalised strength is solved for the agent's own body size, so the body-size percentile
only sizes the body. ``percentile`` sets both. A measured subject (``stature=``, ``mass=``)
and the members of :func:`sample_population` carry a z-score of *normalised* strength instead
(strength for one's size), see :attr:`Agent.absolute`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace
from statistics import NormalDist

import numpy as np
from scipy.special import ndtr

from .database import COMBOS, Curve, Database, MuscleGroup, load_database
from .errors import AgentSpecError, RangeWarning, UnknownNameError
from .interp import pchip
from .schema import AGE_GROUPS, HANDS, SEXES
from .strength import (
    G,
    body_size,
    curve_shape,
    grid_eval,
    passive_moment,
    sample_body,
    size_moments,
    velocity_factor,
)

_NORMAL = NormalDist()
SEX_WORDS = {"m": "M", "male": "M", "man": "M", "f": "F", "female": "F", "woman": "F"}
# Left-handedness, ANSUR II writing hand (men 466 of 4082, women 190 of 1986; "either" excluded).
LEFT_HANDED = {"M": 466 / (3577 + 466), "F": 190 / (1773 + 190)}


def z_score(percentile) -> np.ndarray:
    """Standard-normal quantile of a percentile in (0, 100)."""
    p = np.asarray(percentile, dtype=float)
    if np.any(np.isnan(p)):
        raise AgentSpecError("percentile nan is not a number; expected a percentile in (0, 100)")
    if np.any((p <= 0) | (p >= 100)):
        bad = p[(p <= 0) | (p >= 100)].ravel()[0]
        raise AgentSpecError(f"percentile {bad:g} is outside (0, 100)")
    return np.vectorize(lambda x: _NORMAL.inv_cdf(x / 100.0), otypes=[float])(p)


@dataclass(frozen=True)
class Strength:
    """Result of a strength query, each array of the broadcast batch shape.

    Attributes
    ----------
    tau_max
        The agent's maximum torque of the muscle group [N·m], ≥ 0.
    mean, sd
        Mean and SD of the agent's sex and age group at the same posture and velocity [N·m].
    extrapolated
        True where an angle (the group's own, a grid's neighbour axis or a neighbour factor's)
        lay outside the angles its source measured, so the value was extrapolated: held flat
        at the edge of the measured range (a modelling choice, docs/sass.md).
    outside_rom
        True where the group's own angle lay outside the DOF's range of motion (a posture
        error) and was clamped to the range; only this issues a :class:`RangeWarning`.
    clamped
        ``extrapolated | outside_rom`` (kept for callers written before the two were split).
    """

    tau_max: np.ndarray
    mean: np.ndarray
    sd: np.ndarray
    extrapolated: np.ndarray
    outside_rom: np.ndarray

    @property
    def clamped(self) -> np.ndarray:
        return self.extrapolated | self.outside_rom

    def percent_capable(self, required) -> np.ndarray:
        """Share of the population [%] whose strength exceeds ``|required|`` [N·m]."""
        return percent_capable(required, self.mean, self.sd)


def percent_capable(required, mean, sd) -> np.ndarray:
    """Percent of a normal population (mean, sd [N·m]) stronger than ``|required|``, as 3DSSPP."""
    req = np.abs(np.asarray(required, dtype=float))
    sd = np.asarray(sd, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = (req - mean) / sd
    pc = 100.0 * (1.0 - ndtr(z))
    return np.where(sd > 0, pc, np.where(req <= mean, 100.0, 0.0))


@dataclass(frozen=True, eq=False)
class Agent:
    """One person or a population (arrays over the leading batch axes).

    Build one with :func:`agent_from_spec`, :func:`make_agent`, :meth:`Database.agent` or
    :func:`sample_population`; stack several with :func:`stack`.
    """

    db: Database
    name: np.ndarray  # str
    sex: np.ndarray  # "M" / "F"
    stature: np.ndarray  # [m]
    mass: np.ndarray  # [kg]
    strength_z: np.ndarray
    age_group: np.ndarray
    hand: np.ndarray
    residual: np.ndarray  # (..., n_groups) remaining capacity in [0, 1]
    multiplier: np.ndarray  # (..., n_groups)
    #: True: ``strength_z`` is the z of *absolute* strength within the sex and age group
    #: (percentile agents). False: the z of normalised strength, strength for one's body size
    #: (measured subjects, sampled populations).
    absolute: np.ndarray = None  # bool, the agent's shape; None means all True

    def __post_init__(self):
        if self.absolute is None:
            object.__setattr__(self, "absolute", np.ones(np.shape(self.sex), dtype=bool))

    # -- shape ----------------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, ...]:
        return self.sex.shape

    def __len__(self) -> int:
        return self.shape[0] if self.shape else 1

    def __getitem__(self, index) -> Agent:
        return replace(
            self,
            **{
                f: getattr(self, f)[index]
                for f in (
                    "name",
                    "sex",
                    "stature",
                    "mass",
                    "strength_z",
                    "age_group",
                    "hand",
                    "absolute",
                )
            },
            residual=self.residual[index],
            multiplier=self.multiplier[index],
        )

    # -- anthropometry ---------------------------------------------------------------------
    @property
    def stature_m(self) -> np.ndarray:
        """Stature [m]."""
        return self.stature

    @property
    def mass_kg(self) -> np.ndarray:
        """Body mass [kg]."""
        return self.mass

    @property
    def stature_percentile(self) -> np.ndarray:
        """Percentile of the stature within the agent's sex (ANSUR II normal model)."""
        m = np.where(
            self.sex == "F", self.db.body["F"]["stature_mean"], self.db.body["M"]["stature_mean"]
        )
        sd = np.where(
            self.sex == "F", self.db.body["F"]["stature_sd"], self.db.body["M"]["stature_sd"]
        )
        return 100.0 * ndtr((self.stature - m) / sd)

    @property
    def strength_percentile(self) -> np.ndarray:
        return 100.0 * ndtr(self.strength_z)

    # -- state ----------------------------------------------------------------------------
    def with_fatigue(self, residual) -> Agent:
        """A copy whose residual capacity per muscle group is ``residual`` (..., n_groups)."""
        r = np.broadcast_to(
            np.asarray(residual, dtype=float), (*self.shape, len(self.db.groups))
        ).copy()
        if np.any((r < 0) | (r > 1)):
            raise ValueError("residual capacity must lie in [0, 1]")
        return replace(self, residual=r)

    def describe(self, i=()) -> dict:
        """Plain-data summary of one member (the JSON ``agent`` object of the CLI)."""
        member = self[i] if self.shape else self
        return {
            "name": str(member.name),
            "sex": str(member.sex),
            "percentile": round(float(member.strength_percentile), 3),
            "stature_percentile": round(float(member.stature_percentile), 3),
            "age": str(member.age_group),
            "hand": str(member.hand),
            "stature_m": round(float(member.stature_m), 4),
            "mass_kg": round(float(member.mass_kg), 3),
        }

    # -- strength -------------------------------------------------------------------------
    def strength(
        self,
        dof: str,
        direction: str,
        q,
        qdot=None,
        *,
        side: str = "right",
        dofs: tuple[str, ...] | None = None,
        warn: bool = True,
    ) -> Strength:
        """Strength of one muscle group in posture ``q``.

        Parameters
        ----------
        dof, direction
            The muscle group, e.g. ``("elbow", "flexion")``.
        q
            Joint angles [rad], shape (..., n_dof), in the order of ``dofs`` (default: the
            database's DOFs). The leading axes broadcast against the agent's shape.
        qdot
            Joint velocities [rad/s], same shape, or None for isometric strength.
        side
            ``"right"`` or ``"left"``: which limb, for handedness.
        warn
            Issue a :class:`RangeWarning` when an angle is clamped.
        """
        db = self.db
        g = db.group(dof, direction)
        gi = db.group_index(g)
        dofs = tuple(dofs) if dofs is not None else db.dofs
        col = {d: i for i, d in enumerate(dofs)}
        q = np.asarray(q, dtype=float)
        if q.shape[-1:] != (len(dofs),):
            raise ValueError(f"q has shape {q.shape}; expected (..., {len(dofs)}) for {dofs}")
        if dof not in col:
            raise UnknownNameError("DOF of q", dof, dofs)
        shape = np.broadcast_shapes(q.shape[:-1], self.shape)

        def angle(d):
            return np.broadcast_to(q[..., col[d]], shape) if d in col else np.zeros(shape)

        lo, hi = db.rom[dof]
        theta = angle(dof)
        outside_rom = (theta < lo) | (theta > hi)
        theta = np.clip(theta, lo, hi)
        omega = 0.0 if qdot is None else g.sign * np.asarray(qdot, float)[..., col[dof]]
        mean, sd, fv, extrapolated = self._population(g, theta, angle, omega, qdot, shape)
        factor, nb_extrapolated = self._neighbour_factor(g, angle, shape)
        posture = fv * factor * self._hand_factor(g, side, shape)
        extrapolated = extrapolated | nb_extrapolated
        person, mean, sd = self._person(g, mean, sd, shape)
        capacity = np.broadcast_to(self.residual[..., gi] * self.multiplier[..., gi], shape)
        if warn and np.any(outside_rom):
            warnings.warn(
                f"{g.name}: an angle outside the range of motion of {dof} was clamped to it",
                RangeWarning,
                stacklevel=2,
            )
        return Strength(
            tau_max=person * posture * capacity,
            mean=mean * posture,
            sd=sd * posture,
            extrapolated=np.asarray(extrapolated),
            outside_rom=np.asarray(outside_rom),
        )

    def _population(self, g: MuscleGroup, theta, angle, omega, qdot, shape):
        """Mean and SD of the sex and age group's table at ``theta`` (curves: per unit m·g·h),
        the velocity factor, and where the table was extrapolated beyond its measured angles."""
        db = self.db
        sex = np.broadcast_to(self.sex, shape)
        age = np.broadcast_to(self.age_group, shape)
        mean, sd, fv = np.zeros(shape), np.zeros(shape), np.ones(shape)
        extrapolated = np.zeros(shape, dtype=bool)
        for s, a in COMBOS:
            mask = (sex == s) & (age == a)
            if not mask.any():
                continue
            res = db.resolved[(g.name, s, a)]
            m = res.model
            if isinstance(m, Curve):
                # outside the measured angles the shape is held flat at its edge value
                th = np.clip(theta, m.lo, m.hi)
                ext = th != theta
                shp = curve_shape(th, m.c2, m.c3, m.shape == "gaussian")
                mu, sig = m.c1 * shp, m.c1_sd * shp  # per unit m·g·h
            else:
                nb = angle(m.neighbour) if m.neighbour else 0.0
                mu, ext = grid_eval(m.own, m.nb, m.tau, theta, nb)
                sig, _ = grid_eval(m.own, m.nb, m.sd, theta, nb)
            mean = np.where(mask, res.factor * mu, mean)
            sd = np.where(mask, res.factor * sig, sd)
            extrapolated = extrapolated | (ext & mask)
            if res.velocity is not None and qdot is not None:
                v = res.velocity
                fv = np.where(mask, velocity_factor(omega, v.c4, v.c5, v.c6), fv)
        return mean, sd, fv, extrapolated

    def _person(self, g: MuscleGroup, mean, sd, shape):
        """The agent's strength and the population mean and SD, in N·m at the posture's shape.

        Grids are absolute: ``τ + z·SD``. A curve's population varies in normalised strength
        and in body size, independently: ``T = (c1 + Z₁·sd₁)·mgh``, so ``E[T] = c1·E[mgh]`` and
        ``Var[T] = (c1² + sd₁²)(E[mgh]² + Var[mgh]) − c1²E[mgh]²``. An absolute-percentile agent
        has ``T = E[T] + z·SD[T]`` (its normalised strength solved for its own m·g·h); a
        normalised one ``(c1 + z·sd₁)·mgh``. Strength is floored at 0.1 % of the mean.
        """
        z = np.broadcast_to(self.strength_z, shape)
        if not isinstance(self.db.resolved[(g.name, "M", "18-25")].model, Curve):
            return np.maximum(mean + z * sd, 1e-3 * mean), mean, sd
        db = self.db
        sex = np.broadcast_to(self.sex, shape)
        size_mean, size_var = (
            np.where(sex == "F", size_moments(db.body["F"])[k], size_moments(db.body["M"])[k])
            for k in (0, 1)
        )
        mgh = np.broadcast_to(self.mass_kg * G * self.stature_m, shape)
        var = (mean**2 + sd**2) * (size_mean**2 + size_var) - (mean * size_mean) ** 2
        pop_mean, pop_sd = mean * size_mean, np.sqrt(np.maximum(var, 0.0))
        person = np.where(
            np.broadcast_to(self.absolute, shape), pop_mean + z * pop_sd, (mean + z * sd) * mgh
        )
        return np.maximum(person, 1e-3 * pop_mean), pop_mean, pop_sd

    def tau_max(self, dof: str, direction: str, q, qdot=None, **kw) -> np.ndarray:
        """Maximum torque [N·m] of a muscle group in posture ``q``; see :meth:`strength`."""
        return self.strength(dof, direction, q, qdot, **kw).tau_max

    def passive_torque(self, dof: str, q, *, dofs: tuple[str, ...] | None = None) -> np.ndarray:
        """Passive elastic moment [N·m] at ``dof`` (Riener & Edrich 1999), 0 where none."""
        dofs = tuple(dofs) if dofs is not None else self.db.dofs
        q = np.asarray(q, dtype=float)
        terms = self.db.passive.get(dof)
        if not terms:
            return np.zeros(q.shape[:-1])
        angles = {d: q[..., dofs.index(d)] if d in dofs else 0.0 for d in ("ankle", "knee", "hip")}
        return np.broadcast_to(passive_moment(terms, angles), q.shape[:-1])

    def _neighbour_factor(self, g: MuscleGroup, angle, shape) -> tuple[np.ndarray, np.ndarray]:
        """Product of the group's neighbour-angle factors, and where a neighbour was clamped."""
        f, clamped = np.ones(shape), np.zeros(shape, dtype=bool)
        for factor in self.db.neighbours.get(g.name, ()):
            v, c = pchip(factor.angle, factor.factor, angle(factor.neighbour))
            f, clamped = f * v, clamped | c
        return f, clamped

    def _hand_factor(self, g: MuscleGroup, side: str, shape) -> np.ndarray:
        if side not in HANDS:
            raise ValueError(f"side {side!r}; expected one of {', '.join(HANDS)}")
        if not g.lateral:
            return np.ones(shape)
        k = 0 if side == "right" else 1
        right = self.db.handedness.get((g.name, "right"), (1.0, 1.0))[k]
        left = self.db.handedness.get((g.name, "left"), (1.0, 1.0))[k]
        return np.broadcast_to(np.where(self.hand == "left", left, right), shape)


# -- building agents --------------------------------------------------------------------
def make_agent(
    db: Database | None = None,
    *,
    sex: str = "M",
    percentile: float = 50.0,
    stature_pct: float | None = None,
    strength_pct: float | None = None,
    age: str = "18-25",
    hand: str = "right",
    fatigue: float = 0.0,
    multipliers: dict[str, float] | None = None,
    name: str | None = None,
    stature_m: float | None = None,
    mass_kg: float | None = None,
) -> Agent:
    """One agent from keyword parameters; see the module docstring for what each scales.

    ``stature_m`` and ``mass_kg``, when given, replace the percentile's stature and mass (for a
    measured subject).
    """
    db = db or load_database()
    sex = SEX_WORDS.get(str(sex).lower(), sex)
    if sex not in SEXES:
        raise AgentSpecError(f"sex {sex!r}; expected one of female, male (or F, M)")
    if age not in AGE_GROUPS:
        raise AgentSpecError(f"age {age!r}; expected one of {', '.join(AGE_GROUPS)}")
    if hand not in HANDS:
        raise AgentSpecError(f"hand {hand!r}; expected one of {', '.join(HANDS)}")
    if not 0.0 <= fatigue <= 1.0:
        raise AgentSpecError(f"fatigue {fatigue:g} is outside [0, 1] (the fatigued fraction)")
    names = [g.name for g in db.groups]
    mult = np.ones(len(names))
    for key, v in (multipliers or {}).items():
        if key not in names:
            raise AgentSpecError(
                f"unknown muscle group {key!r}; expected one of {', '.join(names)}"
            )
        if not (math.isfinite(v) and v > 0):
            raise AgentSpecError(f"multiplier {key}={v:g}; expected a finite number > 0")
        mult[names.index(key)] = v
    zs = z_score(stature_pct if stature_pct is not None else percentile)
    zf = z_score(strength_pct if strength_pct is not None else percentile)
    h, m = body_size(db.body[sex], zs, zs)  # the same percentile of stature and of mass
    stature = float(h) if stature_m is None else stature_m
    mass = float(m) if mass_kg is None else mass_kg
    if not 0.5 <= stature <= 2.6:
        raise AgentSpecError(f"stature {stature:g} m is outside [0.5, 2.6] m")
    if not 10.0 <= mass <= 300.0:
        raise AgentSpecError(f"mass {mass:g} kg is outside [10, 300] kg")
    label = name or f"{'female' if sex == 'F' else 'male'}:{percentile:g}"
    return Agent(
        db,
        np.array(label),
        np.array(sex),
        np.array(float(stature)),
        np.array(float(mass)),
        zf,
        np.array(age),
        np.array(hand),
        np.full(len(names), 1.0 - fatigue),
        mult,
        np.array(stature_m is None and mass_kg is None),
    )


SPEC_KEYS = {"age", "hand", "fatigue", "stature_pct", "strength_pct", "name", "stature", "mass"}
_NUMERIC = {
    "fatigue": "fatigue",
    "stature_pct": "stature_pct",
    "strength_pct": "strength_pct",
    "stature": "stature_m",
    "mass": "mass_kg",
}


def agent_from_spec(spec: str, db: Database | None = None) -> Agent:
    """An agent from ``SEX:PERCENTILE[,key=value...]`` or ``NAME[,key=value...]``.

    Keys: ``age`` (18-25, 55-65, >65), ``hand`` (right, left), ``fatigue`` (fatigued fraction in
    [0, 1]), ``stature_pct``, ``strength_pct``, ``stature`` [m], ``mass`` [kg], and
    ``<dof>_<direction>`` for a muscle-group
    multiplier (``elbow_flexion=1.2``). ``NAME`` is a row of the ``agents`` sheet.

    Examples
    --------
    >>> agent_from_spec("male:95,age=55-65,hand=left,fatigue=0.3").describe()["age"]
    '55-65'
    """
    db = db or load_database()
    head, *pairs = [p.strip() for p in str(spec).split(",")]
    kw: dict = {}
    if ":" in head:
        sex, _, pct = head.partition(":")
        if sex.lower() not in SEX_WORDS:
            raise AgentSpecError(f"agent {spec!r}: sex {sex!r}; expected female or male")
        try:
            kw.update(sex=SEX_WORDS[sex.lower()], percentile=float(pct))
        except ValueError:
            raise AgentSpecError(f"agent {spec!r}: percentile {pct!r} is not a number") from None
        kw["name"] = spec
    elif head in db.agents:
        row = db.agents[head]
        kw.update(
            sex=row["sex"],
            percentile=row["percentile"],
            age=row["age_group"],
            hand=row["hand"],
            fatigue=row["fatigue"],
            name=spec,
            multipliers=dict(row["multipliers"]),
            stature_pct=row.get("stature_percentile"),
            strength_pct=row.get("strength_percentile"),
        )
    else:
        raise AgentSpecError(
            f"agent {spec!r}: expected SEX:PERCENTILE (e.g. female:5) or a "
            f"name of the agents sheet ({', '.join(db.agents)})"
        )
    groups = {g.name for g in db.groups}
    for pair in pairs:
        key, eq, value = pair.partition("=")
        key = key.strip()
        if not eq:
            raise AgentSpecError(f"agent {spec!r}: {pair!r} is not key=value")
        if key in ("age", "hand", "name"):
            kw[key] = value
        elif key in _NUMERIC or key in groups:
            try:
                x = float(value)
            except ValueError:
                raise AgentSpecError(f"agent {spec!r}: {key}={value!r} is not a number") from None
            if key in groups:
                kw.setdefault("multipliers", {})[key] = x
            else:
                kw[_NUMERIC[key]] = x
        else:
            raise AgentSpecError(
                f"agent {spec!r}: unknown key {key!r}; expected one of "
                f"{', '.join(sorted(SPEC_KEYS))} or a muscle group "
                "(e.g. elbow_flexion)"
            )
    try:
        return make_agent(db, **kw)
    except AgentSpecError as exc:
        raise AgentSpecError(f"agent {spec!r}: {exc}") from None


def stack(agents: list[Agent]) -> Agent:
    """Stack agents of one database into a population of shape (len(agents),)."""
    if not agents:
        raise ValueError("stack() needs at least one agent")
    db = agents[0].db
    fields = (
        "name",
        "sex",
        "stature",
        "mass",
        "strength_z",
        "age_group",
        "hand",
        "residual",
        "multiplier",
        "absolute",
    )
    return Agent(db, **{f: np.stack([np.asarray(getattr(a, f)) for a in agents]) for f in fields})


def sample_population(
    n: int,
    seed: int | None = None,
    *,
    sexes: tuple[str, ...] = SEXES,
    ages: tuple[str, ...] = ("18-25",),
    db: Database | None = None,
) -> Agent:
    """Draw ``n`` agents from the population distributions.

    Sex and age group are drawn uniformly from ``sexes`` and ``ages``; stature (normal) and
    mass (log-normal) from the bivariate model of ANSUR II with its stature–ln(mass) correlation
    (:func:`sass.strength.sample_body`); the normalised-strength z-score from N(0, 1),
    independent of body size (``absolute`` False); handedness with the ANSUR II left-handed
    share of each sex (11.5 % of men, 9.7 % of women).
    """
    db = db or load_database()
    rng = np.random.default_rng(seed)
    sexes = tuple(SEX_WORDS.get(s.lower(), s) for s in sexes)
    for s in sexes:
        if s not in SEXES:
            raise AgentSpecError(f"sex {s!r}; expected one of {', '.join(SEXES)}")
    for a in ages:
        if a not in AGE_GROUPS:
            raise AgentSpecError(f"age {a!r}; expected one of {', '.join(AGE_GROUPS)}")
    sex = rng.choice(np.array(sexes), n)
    left = rng.random(n) < np.where(sex == "F", LEFT_HANDED["F"], LEFT_HANDED["M"])
    z1, z2 = rng.standard_normal(n), rng.standard_normal(n)
    hm = {x: sample_body(db.body[x], z1, z2) for x in SEXES}
    stature = np.where(sex == "F", hm["F"][0], hm["M"][0])
    mass = np.where(sex == "F", hm["F"][1], hm["M"][1])
    k = len(db.groups)
    return Agent(
        db,
        np.array([f"sample{i}" for i in range(n)]),
        sex,
        stature,
        mass,
        rng.standard_normal(n),
        rng.choice(np.array(ages), n),
        np.where(left, "left", "right"),
        np.ones((n, k)),
        np.ones((n, k)),
        np.zeros(n, dtype=bool),
    )
