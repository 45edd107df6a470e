"""Generate the OpenSim parity fixtures of ``tests/trials/opensim_fixtures/`` with OpenSim 4.6 (bench-only package).

Two planar models built through OpenSim's API and printed to ``.osim``, and OpenSim's own planar gait model:

- ``leg_pin.osim``: ground → thigh by a PlanarJoint (hip path free), PinJoint knee and ankle, offset frames with
  translations and a rotation about z, a COM off the segment axis; one ExternalForce on the foot.
- ``biped_spline_knee.osim``: ground → pelvis by a PlanarJoint; each side a PinJoint hip, a **CustomJoint knee**
  whose rotation is the knee angle and whose x and y translations are **SimmSplines of the knee angle** (the
  shape of gait2392's knee, in metres), a PinJoint ankle and a WeldJoint toe block; one ExternalForce per foot.
- ``gait10dof18musc.osim`` (committed, not generated: see the folder's README): opensim-core's planar
  10-dof gait model in the OpenSim 3 format, with that test's own ExternalLoads layout.

Motions are smooth sums of sines sampled at 100 Hz (``*_coordinates.mot``, degrees), loads are smooth forces with a
moving point and a free torque (``*_grf.mot`` + ``*_external_loads.xml``, same time base), and OpenSim's
``InverseDynamicsTool`` (no low-pass) writes ``*_id.sto``. Run: ``python bench/make_opensim_fixtures.py [OUTDIR]``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import opensim as osim

OUT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "tests/trials/opensim_fixtures"
RATE, DURATION = 100.0, 1.2
KNEE_X = np.radians([-120.0, -90.0, -60.0, -30.0, -10.0, 0.0, 10.0])
KNEE_TX = np.array([-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031])
KNEE_TY = np.array([-0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.3960, -0.3965])
_KEEP: list = []


def V(*x):
    return osim.Vec3(*x)


def body(model, name, mass, com, izz):
    b = osim.Body(name, mass, V(*com), osim.Inertia(izz * 0.9, izz * 0.3, izz, 0, 0, 0))
    model.addBody(b)
    return b


def pin(model, name, parent, p_xyz, p_rz, child, c_xyz, cname):
    j = osim.PinJoint(name, parent, V(*p_xyz), V(0, 0, p_rz), child, V(*c_xyz), V(0, 0, 0))
    j.updCoordinate().setName(cname)
    model.addJoint(j)
    return j


def planar_root(model, name, child, names):
    j = osim.PlanarJoint(name, model.getGround(), V(0, 0, 0), V(0, 0, 0), child, V(0, 0, 0), V(0, 0, 0))
    for k, nm in zip((osim.PlanarJoint.Coord_RotationZ, osim.PlanarJoint.Coord_TranslationX,
                      osim.PlanarJoint.Coord_TranslationY), names, strict=True):
        j.updCoordinate(k).setName(nm)
    model.addJoint(j)


def spline_knee(model, side, femur, tibia):
    """A PinJoint placeholder; :func:`to_custom_knees` turns it into the CustomJoint (OpenSim 4.6's Python
    CustomJoint constructor crashes, so the SpatialTransform is written as XML and read back by OpenSim)."""
    pin(model, f"knee_{side}", femur, (0.0, 0.0, 0.0), 0.0, tibia, (0.0, 0.0, 0.0), f"knee_angle_{side}")


def _axis(name, coord, axis, func):
    return (f'<TransformAxis name="{name}"><coordinates>{coord}</coordinates><axis>{axis}</axis>{func}'
            '</TransformAxis>')


def to_custom_knees(text: str) -> str:
    """Replace each ``knee_<side>`` PinJoint by a CustomJoint: rotation about z = knee angle, x and y translations
    SimmSplines of the knee angle (in the femur's joint frame)."""
    import re
    zero = '<Constant name="function"><value>0</value></Constant>'
    for side in ("r", "l"):
        c = f"knee_angle_{side}"
        spl = [f'<SimmSpline name="function"><x>{" ".join(repr(float(v)) for v in KNEE_X)}</x>'
               f'<y>{" ".join(repr(float(v)) for v in y)}</y></SimmSpline>' for y in (KNEE_TX, KNEE_TY)]
        st = ("<SpatialTransform>" + _axis("rotation1", "", "1 0 0", zero) + _axis("rotation2", "", "0 1 0", zero)
              + _axis("rotation3", c, "0 0 1", '<LinearFunction name="function"><coefficients>1 0</coefficients>'
                      '</LinearFunction>')
              + _axis("translation1", c, "1 0 0", spl[0]) + _axis("translation2", c, "0 1 0", spl[1])
              + _axis("translation3", "", "0 0 1", zero) + "</SpatialTransform>")
        pat = re.compile(rf'<PinJoint name="knee_{side}">(.*?)</PinJoint>', re.S)
        text, n = pat.subn(lambda mt, side=side, st=st: f'<CustomJoint name="knee_{side}">{mt.group(1)}{st}</CustomJoint>',
                          text)
        assert n == 1, side
    return text


def finish(model, coords):
    for i in range(model.getCoordinateSet().getSize()):
        c = model.getCoordinateSet().get(i)
        c.setRangeMin(-100.0)
        c.setRangeMax(100.0)
    model.finalizeConnections()
    model.initSystem()
    assert [model.getCoordinateSet().get(i).getName() for i in range(model.getCoordinateSet().getSize())] == coords


def leg_pin():
    m = osim.Model()
    m.setName("leg_pin")
    m.setGravity(V(0, -9.80665, 0))
    th = body(m, "thigh", 7.2, (0.01, -0.18, 0.0), 0.12)
    sh = body(m, "shank", 3.1, (-0.005, -0.17, 0.0), 0.045)
    ft = body(m, "foot", 1.0, (0.06, -0.03, 0.0), 0.004)
    planar_root(m, "hip_base", th, ("thigh_rz", "hip_tx", "hip_ty"))
    pin(m, "knee", th, (0.0, -0.41, 0.0), 0.05, sh, (0.0, 0.0, 0.0), "knee_angle")
    pin(m, "ankle", sh, (0.0, -0.40, 0.0), 0.0, ft, (-0.02, 0.01, 0.0), "ankle_angle")
    coords = ["thigh_rz", "hip_tx", "hip_ty", "knee_angle", "ankle_angle"]
    finish(m, coords)
    t = np.arange(0, DURATION + 1e-9, 1 / RATE)
    w = 2 * np.pi / DURATION
    motion = {"thigh_rz": np.degrees(0.3 * np.sin(w * t) + 0.1 * np.sin(2 * w * t + 0.4)),
              "hip_tx": 1.2 * t + 0.02 * np.sin(2 * w * t), "hip_ty": 0.9 + 0.02 * np.cos(2 * w * t),
              "knee_angle": np.degrees(-0.6 + 0.5 * np.sin(w * t + 1.0)),
              "knee_rot_unused": None, "ankle_angle": np.degrees(0.2 * np.sin(2 * w * t))}
    motion.pop("knee_rot_unused")
    rot = {"thigh_rz", "knee_angle", "ankle_angle"}
    loads = {"foot": "foot_"}
    grf = {"foot_vx": 80 * np.sin(w * t), "foot_vy": 500 + 200 * np.sin(2 * w * t), "foot_vz": 0 * t,
           "foot_px": 1.2 * t + 0.1 * np.sin(w * t), "foot_py": 0 * t, "foot_pz": 0 * t,
           "foot_tx": 0 * t, "foot_ty": 0 * t, "foot_tz": 3 * np.sin(w * t)}
    return m, coords, t, motion, rot, loads, grf


def biped():
    m = osim.Model()
    m.setName("biped_spline_knee")
    m.setGravity(V(0, -9.80665, 0))
    pel = body(m, "pelvis", 30.0, (-0.05, 0.1, 0.0), 1.2)
    planar_root(m, "ground_pelvis", pel, ("pelvis_tilt", "pelvis_tx", "pelvis_ty"))
    coords = ["pelvis_tilt", "pelvis_tx", "pelvis_ty"]
    for s, dz in (("r", 0.08), ("l", -0.08)):
        fe = body(m, f"femur_{s}", 8.0, (0.0, -0.17, 0.0), 0.13)
        ti = body(m, f"tibia_{s}", 3.3, (0.0, -0.18, 0.0), 0.05)
        ca = body(m, f"calcn_{s}", 1.1, (0.09, -0.02, 0.0), 0.005)
        to = body(m, f"toes_{s}", 0.2, (0.03, 0.0, 0.0), 0.0002)
        pin(m, f"hip_{s}", pel, (-0.07, -0.07, dz), 0.0, fe, (0.0, 0.0, 0.0), f"hip_flexion_{s}")
        spline_knee(m, s, fe, ti)
        pin(m, f"ankle_{s}", ti, (0.0, -0.43, 0.0), 0.0, ca, (0.0, 0.0, 0.0), f"ankle_angle_{s}")
        w = osim.WeldJoint(f"mtp_{s}", ca, V(0.18, -0.03, 0.0), V(0, 0, 0), to, V(0, 0, 0), V(0, 0, 0))
        m.addJoint(w)
        coords += [f"hip_flexion_{s}", f"knee_angle_{s}", f"ankle_angle_{s}"]
    finish(m, coords)
    t = np.arange(0, DURATION + 1e-9, 1 / RATE)
    w = 2 * np.pi / DURATION
    motion = {"pelvis_tilt": np.degrees(0.05 * np.sin(2 * w * t)), "pelvis_tx": 1.3 * t,
              "pelvis_ty": 0.95 + 0.03 * np.cos(2 * w * t)}
    for s, ph in (("r", 0.0), ("l", np.pi)):
        motion[f"hip_flexion_{s}"] = np.degrees(0.4 * np.sin(w * t + ph) + 0.1)
        motion[f"knee_angle_{s}"] = np.degrees(-0.55 + 0.5 * np.sin(w * t + ph + 1.2))   # -60°…+3°
        motion[f"ankle_angle_{s}"] = np.degrees(0.15 * np.sin(2 * w * t + ph))
    rot = {c for c in coords if c not in ("pelvis_tx", "pelvis_ty")}
    loads = {"calcn_r": "r_ground_force_", "calcn_l": "l_ground_force_"}
    grf = {}
    for s, ph in (("r", 0.0), ("l", np.pi)):
        p = f"{s}_ground_force_"
        grf.update({f"{p}vx": 60 * np.sin(w * t + ph), f"{p}vy": 350 + 250 * np.sin(w * t + ph), f"{p}vz": 0 * t,
                    f"{p}px": 1.3 * t + 0.12 * np.sin(w * t + ph), f"{p}py": 0 * t, f"{p}pz": 0 * t,
                    f"{s}_ground_torque_x": 0 * t, f"{s}_ground_torque_y": 0 * t,
                    f"{s}_ground_torque_z": 2 * np.cos(w * t + ph)})
    return m, coords, t, motion, rot, loads, grf


def gait10dof():
    """OpenSim's own planar gait model (``gait10dof18musc_subject01.osim`` of opensim-core's CMC tests, OpenSim 3
    format: joints inside their bodies, a Yamaguchi–Zajac CustomJoint knee whose translations are SimmSplines of the
    knee angle, a CustomJoint pelvis with a constant z offset), muscles and display data removed (README), read as
    it is — not printed by OpenSim 4.6. Loads through that test's own ExternalLoads file (forces on ``calcn_r`` and
    ``calcn_l``, columns ``ground_force_v*``/``1_ground_force_v*``, 3.x ``<datafile>``)."""
    m = osim.Model(str(OUT / "gait10dof18musc.osim"))
    m.setName("gait10dof18musc")                     # the file's stem (its own name is walk_subject01); not printed
    m.initSystem()
    coords = [m.getCoordinateSet().get(i).getName() for i in range(m.getCoordinateSet().getSize())]
    t = np.arange(0, DURATION + 1e-9, 1 / RATE)
    w = 2 * np.pi / DURATION
    motion = {"pelvis_tilt": np.degrees(-0.05 + 0.04 * np.sin(2 * w * t)), "pelvis_tx": 0.6 + 1.3 * t,
              "pelvis_ty": 0.95 + 0.025 * np.cos(2 * w * t), "lumbar_extension": np.degrees(-0.1 + 0.03 * np.sin(2 * w * t))}
    for s, ph in (("r", 0.0), ("l", np.pi)):
        motion[f"hip_flexion_{s}"] = np.degrees(0.35 * np.sin(w * t + ph) + 0.1)
        motion[f"knee_angle_{s}"] = np.degrees(-0.55 + 0.5 * np.sin(w * t + ph + 1.2))   # -60°…+3° (flexion −)
        motion[f"ankle_angle_{s}"] = np.degrees(0.15 * np.sin(2 * w * t + ph))
    motion = {c: motion[c] for c in coords}
    rot = {c for c in coords if c not in ("pelvis_tx", "pelvis_ty")}
    loads = None                                     # the CMC test's own ExternalLoads file (see run)
    grf = {}
    for side, ph, p, q in (("r", 0.0, "ground_force_", "ground_torque_"), ("l", np.pi, "1_ground_force_", "1_ground_torque_")):
        grf.update({f"{p}vx": 60 * np.sin(w * t + ph), f"{p}vy": 380 + 280 * np.sin(w * t + ph), f"{p}vz": 0 * t,
                    f"{p}px": 0.6 + 1.3 * t + 0.12 * np.sin(w * t + ph), f"{p}py": 0 * t,
                    f"{p}pz": (0.08 if side == "r" else -0.08) + 0 * t,
                    f"{q}x": 0 * t, f"{q}y": 0 * t, f"{q}z": 2 * np.cos(w * t + ph)})
    return m, coords, t, motion, rot, loads, grf


#: gait10dof18musc_subject01_walk_grf.xml of opensim-core's CMC tests (commit 214d2022), comments removed and the
#: data file renamed to ours: OpenSim 3 ExternalLoads, one ExternalForce per calcaneus, everything in ground.
GAIT10DOF_LOADS = """<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="30000">
	<ExternalLoads name="WalkingGRF">
		<objects>
			<ExternalForce name="right">
				<isDisabled>false</isDisabled>
				<applied_to_body>calcn_r</applied_to_body>
				<force_expressed_in_body>ground</force_expressed_in_body>
				<point_expressed_in_body>ground</point_expressed_in_body>
				<force_identifier>ground_force_v</force_identifier>
				<point_identifier>ground_force_p</point_identifier>
				<torque_identifier>ground_torque_</torque_identifier>
				<data_source_name>Unassigned</data_source_name>
			</ExternalForce>
			<ExternalForce name="left">
				<isDisabled>false</isDisabled>
				<applied_to_body>calcn_l</applied_to_body>
				<force_expressed_in_body>ground</force_expressed_in_body>
				<point_expressed_in_body>ground</point_expressed_in_body>
				<force_identifier>1_ground_force_v</force_identifier>
				<point_identifier>1_ground_force_p</point_identifier>
				<torque_identifier>1_ground_torque_</torque_identifier>
				<data_source_name>Unassigned</data_source_name>
			</ExternalForce>
		</objects>
		<groups />
		<datafile>gait10dof18musc_grf.mot</datafile>
		<external_loads_model_kinematics_file />
		<lowpass_cutoff_frequency_for_load_kinematics>-1</lowpass_cutoff_frequency_for_load_kinematics>
	</ExternalLoads>
</OpenSimDocument>
"""


def write_mot(path: Path, t, cols: dict, in_degrees: bool):
    names = list(cols)
    with open(path, "w") as fh:
        fh.write(f"{path.stem}\nversion=1\nnRows={t.size}\nnColumns={len(names) + 1}\n"
                 f"inDegrees={'yes' if in_degrees else 'no'}\nendheader\n")
        fh.write("time\t" + "\t".join(names) + "\n")
        np.savetxt(fh, np.column_stack([t] + [cols[n] for n in names]), delimiter="\t", fmt="%.10g")


def external_loads(path: Path, grf_path: Path, loads: dict):
    el = osim.ExternalLoads()
    el.setName(path.stem)
    el.setDataFileName(grf_path.name)
    for bname, prefix in loads.items():
        f = osim.ExternalForce()
        f.setName(f"grf_{bname}")
        f.set_applied_to_body(bname)
        f.set_force_expressed_in_body("ground")
        f.set_point_expressed_in_body("ground")
        f.set_force_identifier(f"{prefix}v")
        f.set_point_identifier(f"{prefix}p")
        f.set_torque_identifier(prefix.replace("force_", "torque_") if "force_" in prefix else f"{prefix}t")
        el.cloneAndAppend(f)
    el.printToXML(str(path))


def run(case):
    m, coords, t, motion, rot, loads, grf = case()
    stem = m.getName()
    committed = loads is None                       # OpenSim's own model and loads file: kept as they are
    osim_path = OUT / f"{stem}.osim"
    if not committed:                               # our models: OpenSim's print
        m.printToXML(str(osim_path))
    if stem == "biped_spline_knee":                 # PinJoint knees → CustomJoints, then OpenSim's own print
        osim_path.write_text(to_custom_knees(osim_path.read_text()))
        osim.Model(str(osim_path)).printToXML(str(osim_path))
    coords_path, grf_path = OUT / f"{stem}_coordinates.mot", OUT / f"{stem}_grf.mot"
    write_mot(coords_path, t, motion, True)
    write_mot(grf_path, t, grf, False)
    xml = OUT / f"{stem}_external_loads.xml"
    if committed:
        xml.write_text(GAIT10DOF_LOADS)
    else:
        external_loads(xml, grf_path, loads)
    tool = osim.InverseDynamicsTool()
    model = osim.Model(str(osim_path))
    tool.setModel(model)
    tool.setCoordinatesFileName(str(coords_path))
    tool.setExternalLoadsFileName(str(xml))
    tool.setLowpassCutoffFrequency(-1.0)
    tool.setStartTime(float(t[0]))
    tool.setEndTime(float(t[-1]))
    tool.setResultsDir(str(OUT))
    tool.setOutputGenForceFileName(f"{stem}_id.sto")
    if not tool.run():
        raise RuntimeError(f"InverseDynamicsTool failed on {stem}")
    print("wrote", stem, rot == rot)


if __name__ == "__main__":
    OUT.mkdir(parents=True, exist_ok=True)
    run(leg_pin)
    run(biped)
    run(gait10dof)
