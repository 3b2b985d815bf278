"""The finite rotation groups of ``Rotation.create_group`` (SciPy's construction:
icosahedral I, octahedral O, tetrahedral T, dihedral Dn, cyclic Cn). Imported on first use
only, so that ``import posekit`` stays cheap."""

import numpy as np

_GOLDEN = (1.0 + np.sqrt(5.0)) / 2.0


def _tetrahedral(cls):
    # the identity, the three half turns, and the eight (½, ±½, ±½, ±½), in SciPy's order
    signs = [(-1, -1, 1), (-1, 1, 1), (1, -1, 1), (1, 1, 1),
             (-1, -1, -1), (-1, 1, -1), (1, -1, -1), (1, 1, -1)]
    g2 = 0.5 * np.array([[1.0, *s] for s in signs])
    return np.concatenate((np.eye(4), g2))


def _octahedral(cls):
    c = np.sqrt(2.0) / 2.0
    g2 = np.array(
        [
            [+c, 0, 0, +c], [0, +c, 0, +c], [0, 0, +c, +c], [0, 0, -c, +c],
            [0, -c, 0, +c], [-c, 0, 0, +c], [0, +c, +c, 0], [0, -c, +c, 0],
            [+c, 0, +c, 0], [-c, 0, +c, 0], [+c, +c, 0, 0], [-c, +c, 0, 0],
        ]
    )
    return np.concatenate((_tetrahedral(cls), g2))


def _icosahedral(cls):
    a, b, c = 0.5, 0.5 / _GOLDEN, _GOLDEN / 2.0
    rows = []
    # the 48 even permutations of (±a, ±b, ±c, 0), in SciPy's order
    for first, rest in (
        (a, [(b, c, 0), (b, -c, 0), (c, 0, b), (c, 0, -b), (-b, c, 0), (-b, -c, 0),
             (-c, 0, b), (-c, 0, -b), (0, b, c), (0, b, -c), (0, -b, c), (0, -b, -c)]),
        (b, [(a, 0, c), (a, 0, -c), (c, a, 0), (c, -a, 0), (-a, 0, c), (-a, 0, -c),
             (-c, a, 0), (-c, -a, 0), (0, c, a), (0, c, -a), (0, -c, a), (0, -c, -a)]),
        (c, [(a, b, 0), (a, -b, 0), (b, 0, a), (b, 0, -a), (-a, b, 0), (-a, -b, 0),
             (-b, 0, a), (-b, 0, -a), (0, a, b), (0, a, -b), (0, -a, b), (0, -a, -b)]),
        (0, [(a, c, b), (a, c, -b), (a, -c, b), (a, -c, -b), (b, a, c), (b, a, -c),
             (b, -a, c), (b, -a, -c), (c, b, a), (c, b, -a), (c, -b, a), (c, -b, -a)]),
    ):
        rows.extend([first, *r] for r in rest)
    return np.concatenate((_tetrahedral(cls), np.array(rows, dtype=float)))


def _cyclic_rotvecs(n, axis):
    thetas = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rv = np.zeros((n, 3))
    rv[:, axis] = thetas
    return rv


def create_group(cls, group, axis="Z"):
    """The rotation group `group` ('I', 'O', 'T', 'Dn', 'Cn') about `axis`, as SciPy."""
    if not isinstance(group, str):
        raise ValueError("`group` argument must be a string")
    permitted = ["x", "y", "z", "X", "Y", "Z"]
    if not isinstance(axis, str) or axis not in permitted:
        raise ValueError("`axis` must be one of " + ", ".join(permitted))
    if group in ("I", "O", "T"):
        symbol, order = group, 1
    elif group[:1] in ("C", "D") and group[1:].isdigit():
        symbol, order = group[:1], int(group[1:])
    else:
        raise ValueError("`group` must be one of 'I', 'O', 'T', 'Dn', 'Cn'")
    if order < 1:
        raise ValueError("Group order must be positive")
    ax = "xyz".index(axis.lower())
    if symbol == "I":
        return cls.from_quat(_icosahedral(cls))
    if symbol == "O":
        return cls.from_quat(_octahedral(cls))
    if symbol == "T":
        return cls.from_quat(_tetrahedral(cls))
    cyc = _cyclic_rotvecs(order, ax)
    if symbol == "C":
        return cls.from_rotvec(cyc)
    # Dn: the cyclic group and n half turns about axes perpendicular to `axis`
    thetas = np.linspace(0, np.pi, order, endpoint=False)
    rv = np.pi * np.stack([np.zeros(order), np.cos(thetas), np.sin(thetas)], axis=1)
    rv = np.roll(rv, ax, axis=1)
    g1 = cls.from_rotvec(cyc).as_rotvec()
    return cls.from_rotvec(np.concatenate((g1, rv)))
