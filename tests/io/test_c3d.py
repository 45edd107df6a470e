"""C3D through ezc3d: the vendored Plug-in Gait trial read as its README describes it, the plates checked against
the type-2 formulas, and broken files (empty, truncated, not a C3D, too many frames, huge values) refused with the
file, the place and what was expected."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from gaitdyn.io import FileFormatError, ReadLimits, parse_c3d, read_c3d

FOLDER = "c3d_plugin_gait_child_btkdata"
FILE = "PiG_Motion-FlatFoot-Full.c3d"


@pytest.fixture(scope="module")
def trial(pig_c3d_trial):
    return pig_c3d_trial


@pytest.fixture(scope="module")
def raw(ref_data):
    return (ref_data / FOLDER / FILE).read_bytes()


def test_contents_match_the_readme(trial):
    assert (trial.point_rate_hz, trial.analog_rate_hz, trial.n_frames, trial.first_frame) == (100, 1000, 315, 147)
    assert trial.time_s[0] == pytest.approx(1.47) and trial.time_s[-1] == pytest.approx(4.61)
    assert trial.body_mass_kg == pytest.approx(47.5) and trial.height_m == pytest.approx(1.505)
    assert set(trial.angles_deg) == {f"{s}{j}Angles" for s in "LR" for j in ("Hip", "Knee", "Ankle", "Pelvis")}
    assert set(trial.joint_centres_m["right"]) == {"hip", "knee", "ankle", "toe"}
    assert (trial.vertical_axis, trial.progression_axis, trial.progression_sign) == (2, 0, 1.0)   # Z up, +X
    assert len(trial.events) == 12
    kinds = {(e.side, e.kind) for e in trial.events}
    assert kinds == {("left", "foot_strike"), ("left", "foot_off"), ("right", "foot_strike"), ("right", "foot_off")}
    assert all(trial.time_s[0] <= e.time_s <= trial.time_s[-1] for e in trial.events)
    # joint centres in metres, thigh ≈ 0.38 m for this 1.5 m child
    jc = trial.joint_centres_m["right"]
    thigh = np.nanmean(np.linalg.norm(jc["hip"] - jc["knee"], axis=1))
    assert 0.3 < thigh < 0.45
    # PiG moments per kg in N·m/kg (file: N·mm/kg)
    assert 0.3 < np.nanmax(np.abs(trial.moments_N_m_per_kg["RHipMoment"][:, 0])) < 3.0


def test_plates_match_type2_formulas(trial, ref_data):
    import ezc3d
    c = ezc3d.c3d(str(ref_data / FOLDER / FILE))
    an = c["data"]["analogs"][0]                                      # (channels, samples)
    ch = np.asarray(c["parameters"]["FORCE_PLATFORM"]["CHANNEL"]["value"]).T - 1
    origin = np.asarray(c["parameters"]["FORCE_PLATFORM"]["ORIGIN"]["value"]).T
    for k, plate in enumerate(trial.plates):
        F_p, M_p = an[ch[k][:3]].T, an[ch[k][3:]].T * 1e-3            # plate frame, N and N·m
        a, b, c_z = origin[k] * 1e-3
        cz = -c_z                                                     # ORIGIN z: surface above the sensor origin
        load = F_p[:, 2] < -100                                       # the subject pushes the plate down
        # type-2 (Kistler/AMTI): COP in the plate frame, force on the subject = −F_p
        with np.errstate(invalid="ignore", divide="ignore"):
            cop_x = (-M_p[:, 1] + cz * F_p[:, 0]) / F_p[:, 2] + a
            cop_y = (M_p[:, 0] + cz * F_p[:, 1]) / F_p[:, 2] + b
        assert np.all(plate.force_N[load, 2] > 100)                  # on the subject, up
        np.testing.assert_allclose(np.abs(plate.force_N[load, 2]), np.abs(F_p[load, 2]), rtol=1e-6)
        # the COP in the lab lies on the plate; its excursion equals the plate-frame one (a rigid map)
        lo, hi = plate.corners_m.min(0) - 0.02, plate.corners_m.max(0) + 0.02      # 2 cm: heel-strike noise
        assert np.all((plate.cop_m[load, :2] >= lo[:2]) & (plate.cop_m[load, :2] <= hi[:2]))
        # a rigid map of the plate frame (this lab: plate x = −lab X, plate y = lab Y)
        np.testing.assert_allclose(plate.cop_m[load, 0] - plate.cop_m[load, 0].mean(),
                                   -(cop_x[load] - cop_x[load].mean()), atol=1e-9)
        np.testing.assert_allclose(plate.cop_m[load, 1] - plate.cop_m[load, 1].mean(),
                                   cop_y[load] - cop_y[load].mean(), atol=1e-9)
    peak = max(np.max(p.force_N[:, 2]) for p in trial.plates) / (trial.body_mass_kg * 9.81)
    assert 1.0 < peak < 1.4


@pytest.mark.parametrize(("cut", "place", "reason"), [
    (0, "header", "empty"),
    (300, "header byte 2", "not a C3D"),
    (300_000, "data section", "truncated"),
])
def test_empty_and_truncated(raw, cut, place, reason):
    with pytest.raises(FileFormatError) as e:
        parse_c3d(raw[:cut], "trial.c3d")
    assert e.value.file == "trial.c3d" and e.value.place == place and reason in e.value.reason, str(e.value)


def test_not_a_c3d_and_frame_limit(raw):
    with pytest.raises(FileFormatError, match="not a C3D"):
        parse_c3d(b"x" * 2000, "notes.c3d")
    with pytest.raises(FileFormatError, match=r"header frames.*315 frames.*at most 100"):
        parse_c3d(raw, "trial.c3d", ReadLimits(max_frames=100))
    # a header announcing 65,000 frames in a 1.4 MB file
    bad = bytearray(raw)
    bad[6:8] = struct.pack("<H", 1)
    bad[8:10] = struct.pack("<H", 65000)
    with pytest.raises(FileFormatError, match="truncated"):
        parse_c3d(bytes(bad), "trial.c3d")
    with pytest.raises(FileFormatError, match="bytes"):
        parse_c3d(raw, "trial.c3d", ReadLimits(max_bytes=1000))


def _small_c3d(tmp_path, values: np.ndarray, labels=("RASI", "LASI")):
    import ezc3d
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [100.0]
    c["parameters"]["POINT"]["LABELS"]["value"] = tuple(labels)
    c["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    pts = np.ones((4, len(labels), values.shape[-1]))
    pts[:3] = values
    c["data"]["points"] = pts
    path = tmp_path / "small.c3d"
    c.write(str(path))
    return path


def test_huge_values_and_gaps(tmp_path):
    n = 20
    v = np.zeros((3, 2, n))
    v[0] = np.linspace(0, 1500, n)
    ok = read_c3d(_small_c3d(tmp_path, v))
    assert ok.n_frames == n and ok.plates == [] and ok.events == [] and ok.body_mass_kg is None
    v[1, 0, 5] = 1e12
    with pytest.raises(FileFormatError, match=r"small.c3d \(label RASI\): values beyond"):
        read_c3d(_small_c3d(tmp_path, v))
    v[:, 0, 5] = np.nan                                      # a gap: read as NaN, not an error
    assert np.isnan(read_c3d(_small_c3d(tmp_path, v)).markers_m["RASI"][5]).all()


def _without_bones(ref_data, tmp_path, *, processing: bool = True, torsion_rad: float | None = None):
    """The vendored trial with Plug-in Gait's bone outputs (*FEP, *FEO, *TIO, …) renamed away, as a lab exports it
    without 'output bones'; optionally without the PiG subject parameters too, or with both tibial torsions set."""
    import ezc3d
    c = ezc3d.c3d(str(ref_data / FOLDER / FILE))
    labels = list(c["parameters"]["POINT"]["LABELS"]["value"])
    bones = {lab for lab in labels if len(lab) == 4 and lab[0] in "LRP" and lab[3] in "OALP"
             and lab[1:3] in ("FE", "TI", "FO", "PE", "TO", "CL", "HN", "HU", "RA", "TR", "HE")}
    c["parameters"]["POINT"]["LABELS"]["value"] = [("X" + lab[1:]) if lab in bones else lab for lab in labels]
    if not processing:
        for k in ("RLegLength", "LLegLength"):
            c["parameters"]["PROCESSING"][k]["value"] = [0.0]
    if torsion_rad is not None:
        for k in ("RTibialTorsion", "LTibialTorsion"):
            c["parameters"]["PROCESSING"][k]["value"] = [torsion_rad]
    path = tmp_path / f"nobones_{int(processing)}_{torsion_rad}.c3d"
    c.write(str(path))
    return path


def test_plug_in_gait_joint_centres_rebuilt_from_markers(trial, ref_data, tmp_path):
    rebuilt = read_c3d(_without_bones(ref_data, tmp_path))
    for side in ("right", "left"):
        assert rebuilt.joint_centre_source[side].startswith("Plug-in Gait's construction")
        for j in ("hip", "knee", "ankle"):                 # 14 mm default markers vs the file's 16 mm: 1 mm
            err = np.nanmax(np.linalg.norm(rebuilt.joint_centres_m[side][j] - trial.joint_centres_m[side][j], axis=1))
            assert err < 0.0012, (side, j, err)
    plain = read_c3d(_without_bones(ref_data, tmp_path, processing=False))
    assert plain.joint_centre_source["right"].startswith("markers: hip by Harrington")
    assert any("estimated from markers" in w for w in plain.warnings)
    for side in ("right", "left"):
        for j in ("hip", "knee", "ankle"):                 # sagittal projection within 2.5 cm RMS
            d = plain.sagittal(plain.joint_centres_m[side][j]) - trial.sagittal(trial.joint_centres_m[side][j])
            assert np.sqrt(np.nanmean(np.sum(d ** 2, axis=1))) < 0.025, (side, j)


def test_tibial_torsion_is_read_and_leaves_the_ankle_centre_where_plug_in_gait_puts_it(trial, ref_data, tmp_path):
    """PiG turns the tibia's axes (the ankle flexion axis) by the tibial torsion, not its ankle centre, which is the
    chord point of TIB, KJC and ANK: with 0.3 rad of torsion on both sides the rebuilt centres are the same and still
    the file's own *TIO (within the 14-vs-16 mm marker difference), and the source says the torsion was read."""
    from gaitdyn.io.c3d import tibial_torsion_rad
    assert tibial_torsion_rad({"RTibialTorsion": 0.2}, "right") == 0.2
    assert tibial_torsion_rad({"LeftTibialTorsion": -0.1}, "left") == -0.1 and tibial_torsion_rad({}, "left") == 0.0
    plain = read_c3d(_without_bones(ref_data, tmp_path))
    turned = read_c3d(_without_bones(ref_data, tmp_path, torsion_rad=0.3))
    for side in ("right", "left"):
        assert "tibial torsion 17.2° read" in turned.joint_centre_source[side]
        assert "torsion" not in plain.joint_centre_source[side]             # the file's own torsion is 0
        for j in ("hip", "knee", "ankle"):
            np.testing.assert_array_equal(turned.joint_centres_m[side][j], plain.joint_centres_m[side][j])
        err = np.nanmax(np.linalg.norm(turned.joint_centres_m[side]["ankle"] - trial.joint_centres_m[side]["ankle"],
                                       axis=1))
        assert err < 0.0012, (side, err)


@pytest.mark.parametrize(("label", "context", "expected"), [
    ("Foot Strike", "Right", ("foot_strike", "right")), ("Foot Off", "Left", ("foot_off", "left")),
    ("Heel Strike", "Left", ("foot_strike", "left")), ("Toe Off", "Right", ("foot_off", "right")),
    ("RHS", "General", ("foot_strike", "right")), ("LTO", "", ("foot_off", "left")),
    ("Right_Foot_Strike", "General", ("foot_strike", "right")), ("Initial Contact", "Left", ("foot_strike", "left")),
    ("Event", "General", (None, None)),
])
def test_event_labels_and_their_synonyms(label, context, expected):
    from gaitdyn.io.c3d import _event_kind
    kind, side = _event_kind(label, context)
    assert (kind, side if kind else None) == expected


def test_a_million_frames_is_refused_before_ezc3d_reads(raw):
    """Frames beyond the header's 16 bits live in TRIAL:ACTUAL_END_FIELD (two 16-bit words): a file announcing a
    million of them is refused from its parameter section, before anything is allocated."""
    bad = bytearray(raw)
    k = raw.index(b"ACTUAL_END_FIELD")
    data = k + len(b"ACTUAL_END_FIELD") + 2 + 1 + 1 + 1          # offset, type, ndim, one dimension
    bad[data:data + 4] = struct.pack("<hh", 16960, 15)           # 15 · 65536 + 16960 = 1,000,000
    with pytest.raises(FileFormatError) as e:
        parse_c3d(bytes(bad), "long.c3d")
    assert e.value.place == "TRIAL:ACTUAL_END_FIELD" and "999853 frames" in e.value.reason, str(e.value)
    assert "at most 200000" in e.value.expected


def _prefixed(ref_data, tmp_path, prefix_of):
    """The vendored trial with each point label renamed by ``prefix_of(i, label)`` (Nexus writes ``Subject:LASI``)."""
    import ezc3d
    c = ezc3d.c3d(str(ref_data / FOLDER / FILE))
    labels = list(c["parameters"]["POINT"]["LABELS"]["value"])
    c["parameters"]["POINT"]["LABELS"]["value"] = [prefix_of(i, lab) for i, lab in enumerate(labels)]
    path = tmp_path / f"prefixed_{len(list(tmp_path.iterdir()))}.c3d"
    c.write(str(path))
    return path


def test_subject_prefixed_labels_read_as_the_plain_ones(trial, ref_data, tmp_path):
    """Vicon Nexus prefixes every point label with the subject's name (``Child:RHipAngles``): the same trial, the same
    angles, moments, joint centres and markers."""
    t = read_c3d(_prefixed(ref_data, tmp_path, lambda _i, lab: f"Child:{lab}"))
    assert t.angles_deg.keys() == trial.angles_deg.keys() and t.markers_m.keys() == trial.markers_m.keys()
    for k, a in trial.angles_deg.items():
        np.testing.assert_array_equal(t.angles_deg[k], a)
    for k, a in trial.moments_N_m_per_kg.items():
        np.testing.assert_array_equal(t.moments_N_m_per_kg[k], a)
    for side in ("right", "left"):
        for j, a in trial.joint_centres_m[side].items():
            np.testing.assert_array_equal(t.joint_centres_m[side][j], a)


def test_two_subjects_in_one_file_are_refused_naming_them(ref_data, tmp_path):
    import ezc3d
    labels = list(ezc3d.c3d(str(ref_data / FOLDER / FILE))["parameters"]["POINT"]["LABELS"]["value"])
    k = labels.index("RHipAngles")
    path = _prefixed(ref_data, tmp_path, lambda i, lab: "Bob:RHipAngles" if i == k + 1 else f"Ann:{lab}")
    with pytest.raises(FileFormatError) as e:
        read_c3d(path)
    assert e.value.place == "POINT:LABELS" and "Ann" in str(e.value) and "Bob" in str(e.value)


def test_dec_files_with_integer_points_are_sized_as_integers(raw):
    """A DEC (processor 85) header's scale is a VAX F float, whose sign bit is bit 7 of its second byte: a positive
    scale means 16-bit integer data, half the size of float data. The header check sizes the data section by it
    (it assumed floats for every DEC file, refusing integer ones as truncated)."""
    from gaitdyn.io.c3d import check_c3d_header
    poff = (raw[0] - 1) * 512
    w = struct.unpack("<10H", raw[2:22])
    n_points, n_analog, first, last, data_block = w[0], w[1], w[2], w[3], w[7]
    int_size = (data_block - 1) * 512 + (last - first + 1) * (4 * n_points + n_analog) * 2
    dec = bytearray(raw[:int_size])
    dec[poff + 3] = 85
    dec[12:16] = bytes((0x80, 0x40, 0, 0))                  # VAX F +1.0: integer data
    assert check_c3d_header(bytes(dec), "dec.c3d", ReadLimits())["frames"] == last - first + 1
    dec[12:16] = bytes((0x80, 0xC0, 0, 0))                  # VAX F −1.0: float data, twice the size
    with pytest.raises(FileFormatError, match="truncated"):
        check_c3d_header(bytes(dec), "dec.c3d", ReadLimits())
