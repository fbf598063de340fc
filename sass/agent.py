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
only sizes the body; the percentile is of the skewed distribution that
:func:`sample_population` draws (:func:`percent_capable` uses the same one). ``percentile``
sets both. A measured subject (``stature=``, ``mass=``) and the members of
:func:`sample_population` carry a z-score of *normalised* strength instead (strength for one's
size), see :attr:`Agent.absolute`.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, replace
from statistics import NormalDist

import numpy as np
from scipy.special import ndtr

from .database import Database, load_database
from .errors import AgentSpecError, NumberError, RangeWarning
from .fatigue import FatigueState
from .numbers import SPEC_BOUNDS, parse_number
from .records import Strength
from .records import percent_capable as normal_percent_capable
from .resolved import GroupSpec, ResolvedStrength, resolve_strength
from .schema import AGE_GROUPS, HANDS, SEXES
from .strength import (
    body_size,
    passive_moment,
    relative_strength_sf,
    sample_body,
    size_moments,
)

__all__ = [
    "Agent",
    "Strength",
    "agent_from_spec",
    "make_agent",
    "percent_capable",
    "sample_population",
    "stack",
    "z_score",
]

_NORMAL = NormalDist()
SEX_WORDS = {"m": "M", "male": "M", "man": "M", "f": "F", "female": "F", "woman": "F"}
# Left-handedness, ANSUR II writing hand (men 466 of 4082, women 190 of 1986; "either" excluded).
LEFT_HANDED = {"M": 466 / (3577 + 466), "F": 190 / (1773 + 190)}


def percent_capable(required, mean, sd, *, db=None, sex=None, group=None) -> np.ndarray:
    """Percent [%] of the population (``mean``, ``sd`` [N·m] of its τmax) stronger than
    ``|required|`` [N·m].

    Without ``db`` the population is normal (as 3DSSPP). With ``db``, ``sex`` (M/F per
    element) and ``group`` (database group index per element), arrays broadcasting with
    ``required``, it is the population :func:`sample_population` draws: a curve group's
    ``T = (c1 + Z·c1_sd)·mgh``, skewed by body size (:func:`sass.strength.relative_strength_sf`
    at ``|required|/mean``, its ``c1_sd/c1`` recovered from ``sd/mean`` and the sex's body-size
    CV), a grid group's normal. A percentile agent then exceeds exactly its percentile of it
    (issue 16 item 8).
    """
    normal = normal_percent_capable(required, mean, sd)
    if db is None:
        return normal
    req = np.abs(np.asarray(required, dtype=float))
    shape = np.broadcast_shapes(req.shape, np.shape(mean), np.shape(sd), np.shape(sex))
    req, mean, sd, sex = (np.broadcast_to(np.asarray(a), shape) for a in (req, mean, sd, sex))
    curve = np.broadcast_to(db.strength_tables.curve[np.asarray(group, dtype=int)], shape)
    out = np.array(normal, dtype=float, copy=True).reshape(shape)
    for s in SEXES:
        m = curve & (sex == s) & (mean > 0)
        if not m.any() or s not in db.body:
            continue
        e, var = size_moments(db.body[s])
        # 1 + CV_T² = (1 + cv1²)(1 + CV_mgh²): the resolved SD of a curve group [computed]
        cv_t2 = (sd[m] / mean[m]) ** 2
        cv1 = np.sqrt(np.maximum((1.0 + cv_t2) / (1.0 + var / e**2) - 1.0, 0.0))
        out[m] = 100.0 * relative_strength_sf(req[m] / mean[m], cv1, db.body[s])
    return out


def z_score(percentile) -> np.ndarray:
    """Standard-normal quantile of a percentile in (0, 100)."""
    p = np.asarray(percentile, dtype=float)
    if np.any(np.isnan(p)):
        raise AgentSpecError("percentile nan is not a number; expected a percentile in (0, 100)")
    if np.any((p <= 0) | (p >= 100)):
        bad = p[(p <= 0) | (p >= 100)].ravel()[0]
        raise AgentSpecError(f"percentile {bad:g} is outside (0, 100)")
    return np.vectorize(lambda x: _NORMAL.inv_cdf(x / 100.0), otypes=[float])(p)


_ARRAYS = (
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


def _read_only(value) -> np.ndarray:
    """A read-only array of ``value`` (a copy unless it is already read-only)."""
    a = np.asarray(value)
    if a.flags.writeable:
        a = a.copy()
        a.setflags(write=False)
    return a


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
    #: The 3CC-r compartments (active, resting, fatigued) per muscle group, (..., n_groups),
    #: advanced by :func:`sass.fatigue.advance`; None means at rest with ``residual`` left.
    fatigue_state: FatigueState | None = None

    def __post_init__(self):
        if self.absolute is None:
            object.__setattr__(self, "absolute", np.ones(np.shape(self.sex), dtype=bool))
        for f in _ARRAYS:  # read-only: an agent is a value, shared by every query
            object.__setattr__(self, f, _read_only(getattr(self, f)))

    def __eq__(self, other) -> bool:
        """Equal agents: the same database and equal arrays (and fatigue state)."""
        if not isinstance(other, Agent):
            return NotImplemented
        if self is other:
            return True
        if self.db != other.db or self.shape != other.shape:
            return False
        if not all(np.array_equal(getattr(self, f), getattr(other, f)) for f in _ARRAYS):
            return False
        a, b = self.fatigue_state, other.fatigue_state
        if a is None or b is None:
            return a is b
        return all(np.array_equal(getattr(a, c), getattr(b, c)) for c in _COMPARTMENTS)

    def __hash__(self) -> int:
        return hash((self.db, self.shape, tuple(np.ravel(self.name).tolist())))

    def __reduce__(self):
        # through the constructor, so the unpickled arrays are read-only again
        return (_agent, (self.db, *(getattr(self, f) for f in _ARRAYS), self.fatigue_state))

    def __repr__(self) -> str:
        if not self.shape:
            return (
                f"Agent({self.name}: {self.sex}, {float(self.stature):.3f} m, "
                f"{float(self.mass):.1f} kg, strength P{float(self.strength_percentile):.0f}, "
                f"age {self.age_group}, {self.hand}-handed)"
            )
        sexes = ", ".join(f"{int(np.sum(self.sex == s))} {s}" for s in ("F", "M"))
        return f"Agent(population of shape {self.shape}: {sexes})"

    # -- shape ----------------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, ...]:
        return self.sex.shape

    def __len__(self) -> int:
        return self.shape[0] if self.shape else 1

    def __getitem__(self, index) -> Agent:
        return replace(
            self,
            **{f: getattr(self, f)[index] for f in _ARRAYS},
            fatigue_state=None if self.fatigue_state is None else self.fatigue_state[index],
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
        f, m = self.db.body["F"], self.db.body["M"]
        mean = np.where(self.sex == "F", f.stature_mean, m.stature_mean)
        sd = np.where(self.sex == "F", f.stature_sd, m.stature_sd)
        return 100.0 * ndtr((self.stature - mean) / sd)

    @property
    def strength_percentile(self) -> np.ndarray:
        return 100.0 * ndtr(self.strength_z)

    # -- state ----------------------------------------------------------------------------
    def with_residual(self, residual) -> Agent:
        """A copy whose residual capacity per muscle group is ``residual`` (..., n_groups),
        at rest (the fatigue model's state restarts from it); 1 = fresh, 0 = exhausted."""
        r = np.broadcast_to(
            np.asarray(residual, dtype=float), (*self.shape, len(self.db.groups))
        ).copy()
        if np.any((r < 0) | (r > 1)):
            raise ValueError("residual capacity must lie in [0, 1]")
        return replace(self, residual=r, fatigue_state=None)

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
        res = self.resolve_strength([g], dofs=dofs, side=side)
        s = res(q, qdot)
        if warn and np.any(s.outside_rom):
            warnings.warn(
                f"{g.name}: an angle outside the range of motion of {dof} was clamped to it",
                RangeWarning,
                stacklevel=2,
            )
        return Strength(*(getattr(s, f)[..., 0] for f in Strength.__dataclass_fields__))

    def resolve_strength(
        self,
        groups: Sequence[GroupSpec] | None = None,
        *,
        dofs: Sequence[str] | None = None,
        side: str = "right",
    ) -> ResolvedStrength:
        """The strength of several muscle groups, resolved once for evaluation at many postures.

        Everything that depends only on the agent and the groups (the serving tables of each
        member's sex and age group, curve parameters, PCHIP slopes, handedness, body-size
        moments, capacity, range of motion) is done here; the result maps ``q`` [rad] of shape
        (..., n_dof) to a :class:`Strength` of arrays (..., n_groups), equal to
        :meth:`strength` of each group. See :func:`sass.resolved.resolve_strength`.

        Parameters
        ----------
        groups
            Database group indices, :class:`~sass.database.MuscleGroup` objects, ``(dof,
            direction)`` pairs or names; None for every group in database order.
        dofs
            The DOF order of ``q`` (default: the database's DOFs).
        side
            ``"right"`` or ``"left"``: which limb, for handedness.

        Examples
        --------
        >>> m50 = agent_from_spec("M50")
        >>> s = m50.resolve_strength([("knee", "flexion"), ("knee", "extension")])
        >>> s(np.zeros(7)).tau_max.shape
        (2,)
        """
        return resolve_strength(self, groups, dofs=dofs, side=side)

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


_COMPARTMENTS = ("active", "resting", "fatigued")


def _agent(db, *arrays) -> Agent:
    """An agent from its database, arrays and fatigue state (unpickling)."""
    *values, state = arrays
    return Agent(db, *values, fatigue_state=state)


# -- building agents --------------------------------------------------------------------
def make_agent(
    *,
    db: Database | None = None,
    sex: str = "M",
    percentile: float = 50.0,
    stature_percentile: float | None = None,
    strength_percentile: float | None = None,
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
    zs = z_score(stature_percentile if stature_percentile is not None else percentile)
    zf = z_score(strength_percentile if strength_percentile is not None else percentile)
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
    "stature_pct": "stature_percentile",
    "strength_pct": "strength_percentile",
    "stature": "stature_m",
    "mass": "mass_kg",
}


def _named(db, head: str, spec: str) -> dict:
    """The make_agent keywords of the agents sheet's row ``head`` (named ``spec``); the
    paper1990 agent is refused while an edited curve leaves it stale (``Database.stale``)."""
    if head == "paper1990" and db.stale:
        raise AgentSpecError(
            f"agent {spec!r}: refused, its stored multipliers no longer give Figure 2 of "
            "the paper with these workbooks: " + "; ".join(str(p) for p in db.stale)
        )
    row = db.agents[head]
    return {
        "sex": row.sex,
        "percentile": row.percentile,
        "age": row.age_group,
        "hand": row.hand,
        "fatigue": row.fatigue,
        "name": spec,
        "multipliers": dict(row.multipliers),
        "stature_percentile": row.stature_percentile,
        "strength_percentile": row.strength_percentile,
    }


def agent_from_spec(spec: str, *, db: Database | None = None) -> Agent:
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
            percentile = parse_number(pct, "percentile", SPEC_BOUNDS["percentile"])
        except NumberError as exc:
            raise AgentSpecError(f"agent {spec!r}: {exc}") from None
        kw.update(sex=SEX_WORDS[sex.lower()], percentile=percentile)
        kw["name"] = spec
    elif head in db.agents:
        kw.update(_named(db, head, spec))
    else:
        raise AgentSpecError(
            f"agent {spec!r}: expected SEX:PERCENTILE (e.g. female:5) or a "
            f"name of the agents sheet ({', '.join(db.agents)})"
        )
    groups = {g.name for g in db.groups}
    seen: set[str] = set()
    for pair in pairs:
        key, eq, value = pair.partition("=")
        key = key.strip()
        if not eq:
            raise AgentSpecError(f"agent {spec!r}: {pair!r} is not key=value")
        if key in seen:  # the last one must not win in silence
            raise AgentSpecError(f"agent {spec!r}: {key} is given twice; give it once")
        seen.add(key)
        if key in ("age", "hand", "name"):
            kw[key] = value
        elif key in _NUMERIC or key in groups:
            bounds = SPEC_BOUNDS["multiplier" if key in groups else key]
            try:
                x = parse_number(value, key, bounds)
            except NumberError as exc:
                raise AgentSpecError(f"agent {spec!r}: {exc}") from None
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
        return make_agent(db=db, **kw)
    except AgentSpecError as exc:
        raise AgentSpecError(f"agent {spec!r}: {exc}") from None


def stack(agents: list[Agent]) -> Agent:
    """Stack agents of one database into a population of shape (len(agents),)."""
    if not agents:
        raise ValueError("stack() needs at least one agent")
    db = agents[0].db
    if any(a.db is not db for a in agents):
        raise ValueError("stack() needs agents of one database; build them from the same one")
    state = None
    if any(a.fatigue_state is not None for a in agents):
        states = [a.fatigue_state or FatigueState.at_rest(a.residual) for a in agents]
        state = FatigueState(*(np.stack([getattr(x, c) for x in states]) for c in _COMPARTMENTS))
    fields_ = {f: np.stack([np.asarray(getattr(a, f)) for a in agents]) for f in _ARRAYS}
    return Agent(db, **fields_, fatigue_state=state)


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
