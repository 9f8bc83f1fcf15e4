"""The motion RAOs of a hull, computed with Capytaine (BEM radiation and diffraction).

The hull frame is Capytaine's and the mesh's: x forward, y port, z up, z = 0 on the mean free
surface. The steps:

- mesh: a box meshed by Capytaine (panels about ``panel_size`` on a side, the two symmetry
  planes used), or a mesh file, clipped at z = 0 (and at the sea bottom); a lid on the
  waterplane (z = 0) removes the irregular frequencies of the interior problem, which for a
  barge fall inside the usual wave band;
- rigid-body DOFs about the origin: the RAOs are those of the origin's motion;
- hydrostatics: Capytaine's stiffness of the wetted mesh with the given mass and centre of
  gravity (the gravity terms of a centre of gravity off the origin included), its integrals
  taken with 2 x 2 Gauss points per panel: one point per panel, the BEM's, underestimates the
  waterplane's second moment (the metacentric radius) on a coarse mesh;
- inertia: mass and radii of gyration about the centre of gravity (principal axes along the
  hull's), moved to the origin;
- radiation and diffraction at every frequency and at the headings 0..180 deg (0..360 - step
  for a hull that is not port/starboard symmetric), the other side mirrored;
- equation of motion (-w^2 (M + A) - i w (B + B_v) + C) X = F, B_v a viscous roll damping
  (:func:`viscous_roll_damping`), then Capytaine's conventions converted to the project's
  (:mod:`.rao_capytaine`).

Capytaine is imported here only when a hull is computed, quietly: its log records, warnings
and progress bars are kept from the output (``progress=True`` shows this module's own bar).
"""
import logging
import math
import warnings
from contextlib import contextmanager

import numpy as np

from .irregular import GRAVITY  # the same g as the waves of the irregular seas
from .rao_capytaine import CAPYTAINE_DOFS, capytaine_table, dataset_coefficients, equation_of_motion

NEEDS_CAPYTAINE = "hull: needs Capytaine, install it with pip install '.[bem]'"
#: Indices (in CAPYTAINE_DOFS) of the DOFs without hydrostatic stiffness, and of roll among them.
_PLANAR = [0, 1, 3, 5]
_ROLL_IN_PLANAR = 2


def hull_rao(hull, progress=False):
    """The :class:`~.rao.RaoTable` (MSS axes, about the origin) of a :class:`HullConfig`."""
    return rao_table_of(hull_hydrodynamics(hull, progress), hull)


def rao_table_of(ds, hull):
    """The table of a dataset from :func:`hull_hydrodynamics`, with the hull's roll damping."""
    inertia, added, damping, stiffness, force = dataset_coefficients(ds, "omega", ds.attrs["hull"])
    omegas = ds["omega"].values
    extra = viscous_roll_damping(omegas, inertia, added, stiffness, hull.roll_damping_ratio)
    rao = equation_of_motion(omegas, inertia, added, damping, stiffness, force, extra)
    source = f"{ds.attrs['hull']} (Capytaine {ds.attrs['capytaine_version']}, {ds.attrs['panels']} panels)"
    return capytaine_table(rao, omegas, ds["wave_direction"].values, source)


def hull_hydrodynamics(hull, progress=False):
    """Capytaine's dataset of the hull (its ``assemble_dataset``): added mass, radiation damping,
    excitation forces, with the hydrostatic stiffness and the inertia matrix about the origin;
    attributes ``hull`` (its name), ``panels``."""
    with quiet():
        cpt = import_capytaine()
        body, name = hull_body(cpt, hull)
        mass = body.mass
        problems = bem_problems(cpt, body, hull, symmetric=_port_starboard_symmetric(body.mesh, hull))
        ds = cpt.assemble_dataset(solve_problems(cpt, problems, progress), hydrostatics=False)
        stiffness = hydrostatic_stiffness(cpt, body, hull)
    dofs = {"influenced_dof": list(CAPYTAINE_DOFS), "radiating_dof": list(CAPYTAINE_DOFS)}
    ds["hydrostatic_stiffness"] = stiffness.sel(dofs).reset_coords(drop=True)
    inertia = rigid_body_inertia(mass, hull.centre_of_gravity, radii_of_gyration(hull, body.mesh))
    ds["inertia_matrix"] = ds["hydrostatic_stiffness"].copy(data=inertia)
    ds.attrs.update(hull=name, panels=int(body.mesh_including_lid.nb_faces))
    return ds


# ---- Capytaine, quietly ------------------------------------------------------------
def import_capytaine():
    """The capytaine module; ValueError if it is not installed. Its import configures the root
    logger when nobody has (a handler printing its warnings): a placeholder handler stops that."""
    root = logging.getLogger()
    placeholder = logging.NullHandler()
    root.addHandler(placeholder)
    try:
        import capytaine
    except ImportError:
        raise ValueError(NEEDS_CAPYTAINE) from None
    finally:
        root.removeHandler(placeholder)
    return capytaine


@contextmanager
def quiet():
    """Capytaine's log records and warnings (mesh resolution, tabulation...) silenced."""
    logger = logging.getLogger("capytaine")
    level = logger.level
    logger.setLevel(logging.CRITICAL + 1)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        logger.setLevel(level)


# ---- the body ----------------------------------------------------------------------
def hull_name(hull):
    if hull.box is not None:
        b = hull.box
        return f"hull box {b.length:g} x {b.beam:g} x {b.draft:g} m"
    return f"hull mesh {hull.mesh}"


def hull_body(cpt, hull):
    """(Capytaine FloatingBody: the wetted hull with a lid, DOFs about the origin, mass and
    centre of gravity; its name)."""
    depth = hull.water_depth_m
    if hull.box is not None:
        mesh = box_mesh(cpt, hull)
        if depth is not None and depth <= hull.box.draft:
            raise ValueError(f"hull.water_depth_m: {depth:g} m is not deeper than the draft {hull.box.draft:g} m")
    else:
        mesh = wetted_mesh(cpt, hull.mesh, depth)
    volume = float(mesh.volume)
    if not volume > 0:
        raise ValueError(f"hull.mesh: {hull.mesh}: the wetted part encloses no volume ({volume:.3g} m^3): "
                         "are its normals pointing into the hull?")
    mass = hull.mass if hull.mass is not None else hull.water_density * volume
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=mesh.generate_lid(z=0.0),
                            dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                            center_of_mass=np.asarray(hull.centre_of_gravity, dtype=float), mass=mass, name="hull")
    return body, hull_name(hull)


def hydrostatic_stiffness(cpt, body, hull):
    """Capytaine's 6 x 6 hydrostatic stiffness of the body (DataArray), Gauss-Legendre 2 points."""
    exact = cpt.FloatingBody(mesh=body.mesh.with_quadrature("Gauss-Legendre 2"),
                             dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                             center_of_mass=body.center_of_mass, mass=body.mass, name="hull")
    return exact.compute_hydrostatic_stiffness(rho=hull.water_density, g=GRAVITY)


def box_panels(box, panel_size=None):
    """(nx, ny, nz) panels along the length, beam (both even: the symmetric mesh) and draft."""
    size = panel_size or min(box.length / 20.0, box.beam / 8.0, box.draft / 3.0)
    return (2 * math.ceil(box.length / (2 * size)), 2 * math.ceil(box.beam / (2 * size)),
            math.ceil(box.draft / size))


def box_mesh(cpt, hull):
    b = hull.box
    return cpt.mesh_parallelepiped(size=(b.length, b.beam, b.draft), center=(0.0, 0.0, -b.draft / 2),
                                   resolution=box_panels(b, hull.panel_size), missing_sides={"top"},
                                   reflection_symmetry=True, name="box")


def wetted_mesh(cpt, path, depth):
    """The part of the mesh file below z = 0 (and above the sea bottom)."""
    try:
        mesh = cpt.load_mesh(str(path))
    except Exception as err:      # each mesh format's reader raises its own
        reason = (str(err).strip().splitlines() or [type(err).__name__])[0].split(". ")[0]
        if "unsupported mesh format" in reason.lower():
            reason += " (built in: .gdf, .mar, .pnl, .hst; .stl, .msh, .dat... need meshio: pip install meshio)"
        raise ValueError(f"hull.mesh: {path}: cannot be read as a mesh: {reason}") from None
    if mesh.nb_faces == 0:
        raise ValueError(f"hull.mesh: {path}: no panels")
    wet = mesh.immersed_part(water_depth=np.inf if depth is None else depth)
    if wet.nb_faces == 0:
        raise ValueError(f"hull.mesh: {path}: no wetted part (no panel below the waterline z = 0, "
                         f"z spans {mesh.z_span[0]:g} .. {mesh.z_span[1]:g} m)")
    return wet


def _port_starboard_symmetric(mesh, hull):
    """Whether mirroring 0..180 deg to the other side is right: the centre of gravity on y = 0
    and, for a mesh, every vertex mirrored in y = 0 on a vertex (the vertices, not the panels:
    clipping splits the waterline panels into triangles, not always the same way on both sides)
    and the wetted surface centred on y = 0. If not, the headings are computed all round."""
    if abs(hull.centre_of_gravity[1]) > 1e-9:
        return False
    if hull.box is not None:
        return True
    from scipy.spatial import cKDTree
    vertices = np.asarray(mesh.vertices)
    size = float(np.ptp(vertices, axis=0).max())
    distance, _ = cKDTree(vertices).query(vertices * np.array([1.0, -1.0, 1.0]))
    areas = np.asarray(mesh.faces_areas)
    moment = float(np.sum(areas * np.asarray(mesh.faces_centers)[:, 1]))
    return bool(np.max(distance) <= 1e-6 * size and abs(moment) <= 1e-6 * size * areas.sum())


# ---- mass --------------------------------------------------------------------------
def radii_of_gyration(hull, mesh):
    """The hull's radii of gyration for roll, pitch, yaw, or the defaults of the schema (0.35 B,
    0.25 L, 0.25 L; L and B of a mesh: the extent of its wetted part)."""
    if hull.radii_of_gyration is not None:
        return tuple(hull.radii_of_gyration)
    if hull.box is not None:
        length, beam = hull.box.length, hull.box.beam
    else:
        vertices = np.asarray(mesh.vertices)
        length, beam = (float(np.ptp(vertices[:, k])) for k in (0, 1))
    return 0.35 * beam, 0.25 * length, 0.25 * length


def rigid_body_inertia(mass, centre_of_gravity, radii):
    """6 x 6 inertia matrix about the origin of a body of ``mass`` whose inertia about the centre
    of gravity r is mass * diag(radii^2): [[m 1, -m [r]x], [m [r]x, I_G - m [r]x^2]]."""
    r = np.asarray(centre_of_gravity, dtype=float)
    skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    inertia_g = mass * np.diag(np.square(radii))
    return np.block([[mass * np.eye(3), -mass * skew], [mass * skew, inertia_g - mass * skew @ skew]])


def viscous_roll_damping(omegas, inertia, added_mass, stiffness, ratio):
    """6 x 6 damping: ``ratio`` of the critical roll damping 2 sqrt(I C44), constant over the
    frequencies, I the roll inertia (rigid + added) at the roll natural frequency.

    I is the roll inertia about the roll axis: the roll entry of the inverse of the (rigid +
    added) mass over surge, sway, roll and yaw, the DOFs with no hydrostatic stiffness, so that
    their inertial coupling to roll (a centre of gravity off the origin, A24) does not count; for
    a hull symmetric about its centre of gravity it is I44 + A44 about that centre less the sway
    coupling. The natural frequency solves w^2 I(w) = C44 on the computed frequencies (A
    interpolated linearly; held at the end frequency if the resonance lies outside).
    """
    c44 = float(stiffness[3, 3])
    if not c44 > 0:
        gm = c44 / (inertia[0, 0] * GRAVITY)
        raise ValueError(f"hull: the roll stiffness C44 = {c44:.4g} N m/rad is not positive (GM {gm:.3g} m): "
                         "the hull is unstable in roll; lower its centre_of_gravity")
    planar = (inertia + added_mass)[:, _PLANAR][:, :, _PLANAR]
    roll_inertia = 1.0 / np.linalg.inv(planar)[:, _ROLL_IN_PLANAR, _ROLL_IN_PLANAR]
    excess = omegas**2 * roll_inertia - c44
    crossing = np.flatnonzero((excess[:-1] < 0) & (excess[1:] >= 0))
    if crossing.size:
        k = crossing[0]
        t = -excess[k] / (excess[k + 1] - excess[k])
        at_resonance = (1 - t) * roll_inertia[k] + t * roll_inertia[k + 1]
    else:
        at_resonance = roll_inertia[0] if excess[0] >= 0 else roll_inertia[-1]
    damping = np.zeros((6, 6))
    damping[3, 3] = 2.0 * ratio * math.sqrt(at_resonance * c44)
    return damping


# ---- the BEM problems --------------------------------------------------------------
def omegas_of(hull):
    low, high = hull.omega_range_rad_s
    return np.linspace(low, high, hull.n_omegas)


def headings_of(hull, symmetric):
    """Capytaine's wave directions (rad): 0..180 deg, or the full circle for an asymmetric hull."""
    step = hull.heading_step_deg
    count = round(180.0 / step) + 1 if symmetric else round(360.0 / step)
    return np.radians(np.arange(count) * step)


def bem_problems(cpt, body, hull, symmetric):
    """Radiation (6 DOFs) and diffraction (every heading) problems, grouped by frequency (each
    frequency's influence matrices are built once)."""
    env = {"water_depth": np.inf if hull.water_depth_m is None else hull.water_depth_m,
           "rho": hull.water_density, "g": GRAVITY}
    problems = []
    for omega in omegas_of(hull):
        group = [cpt.RadiationProblem(body=body, radiating_dof=dof, omega=omega, **env) for dof in CAPYTAINE_DOFS]
        group += [cpt.DiffractionProblem(body=body, wave_direction=beta, omega=omega, **env)
                  for beta in headings_of(hull, symmetric)]
        problems.append(group)
    return problems


def solve_problems(cpt, problems, progress=False):
    """Capytaine's results of every problem, one frequency's group after the other."""
    solver = cpt.BEMSolver()
    groups = problems
    if progress:
        from tqdm import tqdm
        groups = tqdm(problems, desc="hull BEM", unit="frequency", leave=False)
    results = []
    for group in groups:
        for problem in group:
            try:
                results.append(solver.solve(problem, keep_details=False))
            except Exception as err:   # Capytaine's solver raises several kinds, a one-line message each
                reason = (str(err).strip().splitlines() or [type(err).__name__])[0]
                raise ValueError(f"hull: Capytaine failed at omega {problem.omega:g} rad/s: {reason}") from None
    return results
