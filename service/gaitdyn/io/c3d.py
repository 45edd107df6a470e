"""C3D trials from gait labs (Vicon Nexus, Qualisys, …) through ``ezc3d``.

What is read: the point and analog rates and the first frame (time of frame i = (first_frame + i) / rate, ezc3d's
0-based first frame, which is how Nexus times its events); the model outputs ``{L,R}{Hip,Knee,Ankle,Pelvis}Angles``
(deg) and, when present, ``{L,R}{Hip,Knee,Ankle}Moment`` (converted to N·m/kg from ``POINT:MOMENT_UNITS``);
joint centres (``LHJC``/``RHJC``/``LKJC``…, else Plug-in Gait's bone points: femur proximal ``*FEP`` = hip, femur
origin ``*FEO`` = knee, tibia origin ``*TIO`` = ankle; a file without them gets PiG's own construction from its markers
and ``PROCESSING`` subject parameters (:func:`pig_joint_centres`), else a plain marker estimate
(:func:`markers_joint_centres`), and ``joint_centre_source`` says which); markers; force platforms (``FORCE_PLATFORM`` corners,
origin, channels, calibration — ezc3d's platform helper gives force, centre of pressure and free moment in the lab
frame, checked against the type-2 formulas in the tests); the ``EVENT`` group (``Foot Strike``/``Foot Off`` per
``Left``/``Right`` context); ``PROCESSING:Bodymass`` and ``Height``; the progression axis (the horizontal lab axis
along which the pelvis travels most, with its sign) and the vertical (the axis the plates' mean force points along,
else ``POINT:Y_SCREEN``, else Z).

Before ezc3d sees the file its 512-byte header is checked in Python: the signature, the frame count against
:class:`~gaitdyn.io.errors.ReadLimits` and the file size against what the header announces (ezc3d silently reads
a truncated file as a shorter trial). Lengths are returned in metres, forces in N, moments in N·m.
"""

from __future__ import annotations

import os
import struct
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .c3d_plates import platforms
from .errors import DEFAULT_LIMITS, FileFormatError, ReadLimits

__all__ = ["C3DTrial", "Plate", "Event", "read_c3d", "parse_c3d", "check_c3d_header", "detect_axes",
           "pig_joint_centres", "markers_joint_centres", "tibial_torsion_rad"]

ANGLE_LABELS = tuple(f"{s}{j}Angles" for s in "LR" for j in ("Hip", "Knee", "Ankle", "Pelvis"))
MOMENT_LABELS = tuple(f"{s}{j}Moment" for s in "LR" for j in ("Hip", "Knee", "Ankle"))
_LENGTH = {"mm": 1e-3, "cm": 1e-2, "m": 1.0, "in": 0.0254}
_MOMENT = {"Nmm": 1e-3, "N.mm": 1e-3, "Nm": 1.0, "N.m": 1.0}
# joint centres: explicit labels first, then Plug-in Gait bone points
JOINT_CENTRE_LABELS = {"hip": ("{s}HJC", "{s}FEP"), "knee": ("{s}KJC", "{s}FEO"), "ankle": ("{s}AJC", "{s}TIO")}


@dataclass
class Plate:
    """One force platform at the analog rate, in the lab frame: ``force_N`` (m, 3) on the subject, ``cop_m`` (m, 3),
    ``free_moment_N_m`` (m, 3) (the couple about the vertical at the COP), ``corners_m`` (4, 3)."""

    index: int
    force_N: np.ndarray
    cop_m: np.ndarray
    free_moment_N_m: np.ndarray
    corners_m: np.ndarray
    origin_m: np.ndarray
    type: int
    side: str | None = None        # the foot on it when the caller knows (a JSON trial); None: nearest foot


@dataclass(frozen=True)
class Event:
    side: str          # 'right' | 'left'
    kind: str          # 'foot_strike' | 'foot_off'
    time_s: float


@dataclass
class C3DTrial:
    source: str
    point_rate_hz: float
    analog_rate_hz: float
    first_frame: int
    n_frames: int
    angles_deg: dict[str, np.ndarray]
    moments_N_m_per_kg: dict[str, np.ndarray]
    joint_centres_m: dict[str, dict[str, np.ndarray]]
    markers_m: dict[str, np.ndarray]
    plates: list[Plate]
    events: list[Event]
    body_mass_kg: float | None
    height_m: float | None
    vertical_axis: int
    progression_axis: int
    progression_sign: float
    warnings: list[str] = field(default_factory=list)
    joint_centre_source: dict[str, str] = field(default_factory=dict)

    @property
    def time_s(self) -> np.ndarray:
        return (self.first_frame + np.arange(self.n_frames)) / self.point_rate_hz

    @property
    def analog_time_s(self) -> np.ndarray:
        m = self.plates[0].force_N.shape[0] if self.plates else 0
        return self.first_frame / self.point_rate_hz + np.arange(m) / self.analog_rate_hz

    def sagittal(self, xyz: np.ndarray) -> np.ndarray:
        """Lab (…, 3) → sagittal (…, 2): x along the progression (forward +), y up."""
        xyz = np.asarray(xyz, float)
        return np.stack([self.progression_sign * xyz[..., self.progression_axis], xyz[..., self.vertical_axis]], -1)

    def mediolateral_sign(self) -> tuple[int, float]:
        """The lab axis and sign of the sagittal +z (x forward × y up, pointing to the subject's right)."""
        e = np.zeros((3, 3))
        fwd, up = np.zeros(3), np.zeros(3)
        fwd[self.progression_axis], up[self.vertical_axis] = self.progression_sign, 1.0
        z = np.cross(fwd, up)
        k = int(np.argmax(np.abs(z)))
        del e
        return k, float(np.sign(z[k]))


def _chord(wand, prox, lat, delta):
    """Plug-in Gait's chord function: the joint centre J in the plane (wand, prox, lat) at ``delta`` from the lateral
    marker with the angle prox–J–lat a right angle (Thales), on the side of the line away from the wand's normal."""
    u = prox - lat
    L = np.linalg.norm(u, axis=1, keepdims=True)
    u = u / L
    nrm = np.cross(wand - lat, prox - lat)
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    w = np.cross(nrm, u)
    ca = np.clip(delta / L, -1.0, 1.0)
    return lat + delta * (ca * u + np.sqrt(1.0 - ca ** 2) * w)


def pig_joint_centres(markers: dict[str, np.ndarray], processing: dict[str, float],
                      side: str) -> tuple[dict[str, np.ndarray], str]:
    """Hip, knee and ankle centres as Plug-in Gait constructs them, from its markers and subject parameters
    (``PROCESSING``: leg length, ASIS–trochanter distance, inter-ASIS distance, knee and ankle widths, marker
    diameter) [m], or ({}, "") when something is missing.

    Hip: Davis et al. 1991 in the pelvis frame (origin the ASIS midpoint, y to the left ASIS, x anterior in the plane
    of the ASIS and the PSIS midpoint, z up): C = 0.115 L − 15.3 mm, θ = 0.5 rad, β = 18°,
    x = C cos θ sin β − (d_AT + r) cos β, y = ∓(C sin θ − a/2), z = −C cos θ cos β − (d_AT + r) sin β (r the marker
    radius; d_AT = 0.1288 L − 48.56 mm when the file has 0). Knee and ankle: the chord function with the thigh and
    tibia wands (THI, TIB) at half the knee/ankle width + r from KNE and ANK. Tibial torsion (``PROCESSING``
    ``{R,L}TibialTorsion`` in radians as Nexus writes it, or ``Right/LeftTibialTorsion``) is read and reported. PiG
    applies it to the tibia's axes only: it rotates them about its long axis by it to get the ankle flexion
    axis (the torsioned tibia, which orients the foot and the 3-D ankle angles and moments), while the ankle centre
    is the chord point of TIB, KJC and ANK, which does not depend on it (pyCGM's ``ankleJointCenter``, a
    reproduction of Nexus's PiG checked against it; Baker 2013). A sagittal model uses the centres only, so the
    torsion changes none of our outputs. On the vendored PiG trial this reproduces the file's own joint centres (``*FEP``,
    ``*FEO``, ``*TIO``) to < 0.01 mm with its 16 mm markers, and to 1 mm with the 14 mm default."""
    s = "R" if side == "right" else "L"
    need_m = ("LASI", "RASI", f"{s}THI", f"{s}KNE", f"{s}TIB", f"{s}ANK")
    need_p = (f"{s}LegLength", f"{s}KneeWidth", f"{s}AnkleWidth")
    if any(m not in markers for m in need_m) or any(not processing.get(p) for p in need_p):
        return {}, ""
    la, ra = markers["LASI"], markers["RASI"]
    if "LPSI" in markers and "RPSI" in markers:
        sac = (markers["LPSI"] + markers["RPSI"]) / 2
    elif "SACR" in markers:
        sac = markers["SACR"]
    else:
        return {}, ""
    r = processing.get("MarkerDiameter", 14.0) / 2.0
    leg = processing[f"{s}LegLength"]
    d_at = processing.get(f"{s}AsisTrocanterDistance") or 0.1288 * leg - 48.56
    o = (la + ra) / 2
    y = la - ra
    a_half = processing.get("InterAsisDistance") or None
    a_half = (a_half / 2.0) if a_half else float(np.nanmean(np.linalg.norm(y, axis=1))) * 500.0
    y = y / np.linalg.norm(y, axis=1, keepdims=True)
    xa = o - sac
    x = xa - np.sum(xa * y, axis=1, keepdims=True) * y
    x = x / np.linalg.norm(x, axis=1, keepdims=True)
    z = np.cross(x, y)
    C, th, be = 0.115 * leg - 15.3, 0.5, np.radians(18.0)
    hx = C * np.cos(th) * np.sin(be) - (d_at + r) * np.cos(be)
    hy = (1.0 if side == "right" else -1.0) * (C * np.sin(th) - a_half)
    hz = -C * np.cos(th) * np.cos(be) - (d_at + r) * np.sin(be)
    hip = o + (hx * x + hy * y + hz * z) / 1000.0
    knee = _chord(markers[f"{s}THI"], hip, markers[f"{s}KNE"], (processing[f"{s}KneeWidth"] / 2 + r) / 1000.0)
    ankle = _chord(markers[f"{s}TIB"], knee, markers[f"{s}ANK"], (processing[f"{s}AnkleWidth"] / 2 + r) / 1000.0)
    torsion = tibial_torsion_rad(processing, side)
    note = (f"; tibial torsion {np.degrees(torsion):.1f}° read: PiG turns the ankle flexion axis by it, not the ankle "
            "centre" if torsion else "")
    how = (f"Plug-in Gait's construction from markers and PROCESSING parameters (Davis 1991 hip, chord knee and ankle; "
           f"marker diameter {2 * r:g} mm{'' if 'MarkerDiameter' in processing else ' assumed'}{note})")
    return {"hip": hip, "knee": knee, "ankle": ankle}, how


def tibial_torsion_rad(processing: dict[str, float], side: str) -> float:
    """PiG's tibial torsion of one side [rad]: ``PROCESSING:{R,L}TibialTorsion`` (Nexus writes radians), else
    ``Right/LeftTibialTorsion``, else 0."""
    s, full = ("R", "Right") if side == "right" else ("L", "Left")
    return float(processing.get(f"{s}TibialTorsion") or processing.get(f"{full}TibialTorsion") or 0.0)


def markers_joint_centres(markers: dict[str, np.ndarray], side: str) -> dict[str, np.ndarray]:
    """Hip, knee and ankle centres of one side from a conventional marker set (PiG/CGM/Helen Hayes) [m], or {}.

    Hip (Harrington et al. 2007, J Biomech 40:595, their regression in the pelvis frame: origin the ASIS midpoint,
    z to the right ASIS, x anterior, y up): x = −0.24 PD − 9.9 mm, y = −0.30 PW − 10.9 mm, z = ±(0.33 PW + 7.3 mm),
    PW the inter-ASIS width and PD the ASIS-to-PSIS-midpoint depth. Knee and ankle: the lateral epicondyle (KNE) and
    malleolus (ANK) markers, whose medial offset to the joint centre vanishes in the sagittal projection."""
    s = "R" if side == "right" else "L"
    need = ("LASI", "RASI", f"{s}KNE", f"{s}ANK")
    if any(m not in markers for m in need):
        return {}
    la, ra = markers["LASI"], markers["RASI"]
    if "LPSI" in markers and "RPSI" in markers:
        psis = (markers["LPSI"] + markers["RPSI"]) / 2
    elif "SACR" in markers:
        psis = markers["SACR"]
    else:
        return {}
    o = (la + ra) / 2
    z = ra - la
    pw = np.linalg.norm(z, axis=1, keepdims=True)
    z = z / pw
    xa = o - psis
    pd = np.linalg.norm(xa, axis=1, keepdims=True)
    x = xa - np.sum(xa * z, axis=1, keepdims=True) * z
    x = x / np.linalg.norm(x, axis=1, keepdims=True)
    y = np.cross(z, x)
    sign = 1.0 if side == "right" else -1.0
    hx, hy, hz = -0.24 * pd - 0.0099, -0.30 * pw - 0.0109, sign * (0.33 * pw + 0.0073)
    hip = o + hx * x + hy * y + hz * z
    return {"hip": hip, "knee": markers[f"{s}KNE"], "ankle": markers[f"{s}ANK"]}


def detect_axes(markers: dict[str, np.ndarray], plates: list, y_screen: str = "+Z", warnings: list | None = None,
                name: str = "c3d") -> tuple[int, int, float]:
    """(vertical axis, progression axis, progression sign) of a lab: the vertical is the axis the plates' force
    points along (else ``POINT:Y_SCREEN``, else Z); the progression is the horizontal axis along which the pelvis
    markers (LASI, RASI, LPSI, RPSI, PELO or SACR; else all markers) travel most, with the sign of that travel."""
    if plates:
        tot = sum(np.abs(p.force_N).sum(0) for p in plates)
        vertical = int(np.argmax(tot))
    else:
        vertical = "XYZ".index(y_screen[-1]) if y_screen[-1:] in ("X", "Y", "Z") else 2
    pel = [markers[m] for m in ("LASI", "RASI", "LPSI", "RPSI", "PELO", "SACR") if m in markers]
    if not pel:
        pel = list(markers.values())
    if not pel:
        raise FileFormatError(name, "POINT:LABELS", "no markers to find the walking direction",
                              "pelvis markers (LASI, RASI, LPSI, RPSI) or any marker")
    import warnings as _w
    with _w.catch_warnings():
        _w.simplefilter("ignore", RuntimeWarning)
        centre = np.nanmean(np.stack(pel), axis=0)
    ok = np.isfinite(centre).all(1)
    if ok.sum() < 2:
        raise FileFormatError(name, "pelvis markers", "fewer than 2 frames with pelvis markers",
                              "pelvis markers over the trial")
    disp = centre[ok][-1] - centre[ok][0]
    disp[vertical] = 0.0
    prog = int(np.argmax(np.abs(disp)))
    sign = 1.0 if disp[prog] >= 0 else -1.0
    if np.abs(disp[prog]) < 0.2 and warnings is not None:
        warnings.append(f"the pelvis travels only {abs(disp[prog]):.2f} m: progression axis uncertain")
    return vertical, prog, sign


def check_c3d_header(raw: bytes, name: str, limits: ReadLimits) -> dict:
    """Signature, frames and size from the 512-byte header (raises FileFormatError naming what is wrong)."""
    if len(raw) == 0:
        raise FileFormatError(name, "header", "the file is empty", "a C3D file (512-byte header, parameters, data)")
    if len(raw) < 512 or raw[1] != 0x50:
        raise FileFormatError(name, "header byte 2", "not a C3D file (no 0x50 signature in the first 512 bytes)",
                              "a C3D file")
    pblock = raw[0]
    poff = (pblock - 1) * 512
    if poff + 4 > len(raw) or pblock < 2:
        raise FileFormatError(name, "header word 1", f"parameter section at block {pblock} is outside the file",
                              "a complete C3D file")
    proc = raw[poff + 3]
    endian = ">" if proc == 86 else "<"
    if proc not in (84, 85, 86):
        raise FileFormatError(name, "parameter header byte 4", f"unknown processor type {proc}",
                              "84 (Intel), 85 (DEC) or 86 (MIPS)")
    w = struct.unpack(endian + "10H", raw[2:22])
    n_points, n_analog_per_frame, first, last = w[0], w[1], w[2], w[3]
    data_block = struct.unpack(endian + "H", raw[16:18])[0]
    if proc == 85:      # DEC: a VAX F float, its sign in bit 7 of the second byte (all that is needed here)
        scale = -1.0 if raw[13] & 0x80 else 1.0
    else:
        scale = struct.unpack(endian + "f", raw[12:16])[0]
    frames = last - first + 1
    if frames > limits.max_frames:
        raise FileFormatError(name, "header frames", f"{frames} frames", f"at most {limits.max_frames} frames")
    if frames <= 0 and last != 65535:
        raise FileFormatError(name, "header frames", f"first frame {first}, last frame {last}", "at least one frame")
    params = _frame_parameters(raw, poff, endian)
    frames = max([frames] + [v for v in params.values() if v is not None])
    if frames > limits.max_frames:
        where = next((k for k, v in params.items() if v == frames), "header frames")
        raise FileFormatError(name, where, f"{frames} frames", f"at most {limits.max_frames} frames")
    word = 4 if scale < 0 else 2
    need = (data_block - 1) * 512 + max(frames, 0) * (4 * n_points + n_analog_per_frame) * word
    if len(raw) < need:
        raise FileFormatError(name, "data section", f"truncated: {len(raw)} bytes but the header announces "
                              f"{max(frames, 0)} frames of {n_points} points and {n_analog_per_frame} analog samples "
                              f"({need} bytes)", "the complete file as the lab system wrote it")
    return {"frames": frames, "points": n_points, "analog_per_frame": n_analog_per_frame}


def _frame_parameters(raw: bytes, poff: int, endian: str) -> dict[str, int | None]:
    """``POINT:FRAMES`` and ``TRIAL:ACTUAL_START_FIELD``/``ACTUAL_END_FIELD`` (frames beyond the header's 16 bits)
    from the parameter section, walked record by record in Python before ezc3d allocates anything."""
    out: dict[str, int | None] = {"POINT:FRAMES": None, "TRIAL:ACTUAL_END_FIELD": None}
    groups: dict[int, str] = {}
    found: dict[tuple[int, str], tuple[int, bytes]] = {}
    i, end = poff + 4, min(len(raw), poff + 512 * max(1, raw[poff + 2]))
    for _ in range(5000):
        if i + 2 > end:
            break
        nlen, gid = struct.unpack("bb", raw[i:i + 2])
        if nlen == 0:
            break
        nlen = abs(nlen)
        pname = raw[i + 2:i + 2 + nlen].decode("latin-1").upper()
        j = i + 2 + nlen
        if j + 2 > end:
            break
        (nxt,) = struct.unpack(endian + "h", raw[j:j + 2])
        if gid < 0:
            groups[-gid] = pname
        elif j + 4 <= end:
            dtype, ndim = struct.unpack("bB", raw[j + 2:j + 4])
            dims = raw[j + 4:j + 4 + ndim]
            count = int(np.prod(list(dims))) if ndim else 1
            size = abs(dtype) * count
            found[(gid, pname)] = (dtype, raw[j + 4 + ndim:j + 4 + ndim + size])
        if nxt <= 0:
            break
        i = j + nxt
    ids = {v: k for k, v in groups.items()}

    def ints(group, pname):
        entry = found.get((ids.get(group, -1), pname))
        if entry is None or entry[0] != 2 or len(entry[1]) < 2:
            return None
        return [v & 0xFFFF for v in struct.unpack(endian + f"{len(entry[1]) // 2}h", entry[1])]

    f = ints("POINT", "FRAMES")
    out["POINT:FRAMES"] = f[0] if f else None
    a, b = ints("TRIAL", "ACTUAL_START_FIELD"), ints("TRIAL", "ACTUAL_END_FIELD")
    if a and b and len(a) >= 2 and len(b) >= 2:
        out["TRIAL:ACTUAL_END_FIELD"] = (b[0] + 65536 * b[1]) - (a[0] + 65536 * a[1]) + 1
    return out


def read_c3d(path, limits: ReadLimits = DEFAULT_LIMITS, *, name: str | None = None) -> C3DTrial:
    path = Path(path)
    name = name or path.name
    size = path.stat().st_size
    if size > limits.max_bytes:
        raise FileFormatError(name, "", f"the file has {size} bytes", f"at most {limits.max_bytes} bytes")
    return parse_c3d(path.read_bytes(), name, limits, path=path)


def parse_c3d(raw: bytes, name: str = "trial.c3d", limits: ReadLimits = DEFAULT_LIMITS, *,
              path: Path | None = None) -> C3DTrial:
    if len(raw) > limits.max_bytes:
        raise FileFormatError(name, "", f"the file has {len(raw)} bytes", f"at most {limits.max_bytes} bytes")
    check_c3d_header(raw, name, limits)
    import ezc3d  # imported here: only trials need it
    tmp = None
    try:
        if path is None:                                   # ezc3d reads from a path only
            fd, tmp = tempfile.mkstemp(suffix=".c3d")
            with os.fdopen(fd, "wb") as fh:
                fh.write(raw)
        try:
            c = _with_platforms(ezc3d, str(path or tmp))
        except (OSError, RuntimeError, ValueError, IndexError) as exc:
            try:                                            # a platform the helper cannot read: the rest may do
                c = ezc3d.c3d(str(path or tmp))
                c["data"]["platform"] = []
                c["_platform_error"] = str(exc)[:200]
            except (OSError, RuntimeError, ValueError, IndexError) as exc2:
                raise FileFormatError(name, "", f"ezc3d cannot read it ({str(exc2)[:160]})", "a valid C3D file") from None
    finally:
        if tmp:
            os.unlink(tmp)
    return _from_ezc3d(c, name, limits)


def _with_platforms(ezc3d, file: str):
    """ezc3d's dictionary of the file with ``data.platform`` filled: by :func:`.c3d_plates.platforms` (the same
    numbers from whole arrays) for plate types 2 and 4, else by ezc3d's own helper (one Python call per analog
    sample and plate: ~0.4 s for a 10 s trial at 1 kHz)."""
    c = ezc3d.c3d(file)
    plates = platforms(c)
    if plates is None:
        return ezc3d.c3d(file, extract_forceplat_data=True)
    c["data"]["platform"] = plates
    return c


_STRIKE = ("foot strike", "heel strike", "initial contact", "foot contact", "hs", "ic", "fs")
_OFF = ("foot off", "toe off", "final contact", "to", "fo")


def _event_kind(label: str, context: str) -> tuple[str | None, str | None]:
    """(kind, side) of an EVENT: Nexus's ``Foot Strike``/``Foot Off`` in a ``Left``/``Right`` context, and the usual
    synonyms (Heel Strike, Toe Off, Initial Contact; ``RHS``, ``LTO``, ``Right_Foot_Strike`` with a General context)."""
    lab = label.strip().lower().replace("_", " ").replace("-", " ")
    side = {"right": "right", "left": "left", "r": "right", "l": "left"}.get(context.strip().lower())
    for prefix, sd in (("right ", "right"), ("left ", "left"), ("r ", "right"), ("l ", "left")):
        if lab.startswith(prefix):
            lab, side = lab[len(prefix):], side or sd
    if side is None and len(lab) in (3, 4) and lab[0] in "rl" and lab[1:] in _STRIKE + _OFF:   # RHS, LTO
        side, lab = ("right" if lab[0] == "r" else "left"), lab[1:]
    kind = "foot_strike" if lab in _STRIKE else "foot_off" if lab in _OFF else None
    return kind, side


def _param(c, group: str, key: str, default=None):
    try:
        v = c["parameters"][group][key]["value"]
    except KeyError:
        return default
    if isinstance(v, np.ndarray):
        return v.tolist() if v.size else default
    return v if (v is not None and (not hasattr(v, "__len__") or len(v))) else default


def _finite(name, place, x, limit):
    bad = np.isfinite(x) & (np.abs(x) > limit)
    if np.any(bad):
        raise FileFormatError(name, place, f"values beyond ±{limit:g} (largest {np.nanmax(np.abs(x)):.3g})",
                              "finite values of a physical size")


def _from_ezc3d(c, name: str, limits: ReadLimits) -> C3DTrial:
    """The trial from ezc3d's dictionary: points and their rate, model outputs and markers, joint centres, plates,
    events, subject and the lab's axes (each step below names the C3D parameters it reads)."""
    warnings: list[str] = []
    rate, first, n, xyz = _points(c, name, limits)
    angles, moments, markers = _point_signals(c, xyz, name, limits)
    jc, jc_source = _joint_centres(markers, _processing(c), warnings)
    plates, arate = _plates(c, name, limits, warnings)
    events = _events(c, name, warnings)
    mass, height = _subject_size(c, name)
    y_screen = str((_param(c, "POINT", "Y_SCREEN", ["+Z"]) or ["+Z"])[0]).strip().upper()
    vertical, prog, sign = detect_axes(markers, plates, y_screen, warnings, name)
    return C3DTrial(name, rate, arate, first, n, angles, moments, jc, markers, plates, events, mass, height,
                    vertical, prog, sign, warnings, jc_source)


def _points(c, name: str, limits: ReadLimits) -> tuple[float, int, int, dict[str, np.ndarray]]:
    """``POINT:RATE`` (0, 10000] Hz, the first frame, the number of frames n and every labelled point (``POINT:LABELS`` then ``LABELS2``)
    as (n, 3) in the file's units, with 2 ≤ n ≤ the frame limit."""
    rate = float(c["header"]["points"]["frame_rate"])
    if not np.isfinite(rate) or rate <= 0 or rate > 10_000:
        raise FileFormatError(name, "POINT:RATE", f"point rate {rate!r}", "a rate in (0, 10000] Hz")
    first = int(c["header"]["points"]["first_frame"])
    pts = np.asarray(c["data"]["points"], float)            # (4, n_labels, n_frames)
    n = pts.shape[2]
    if n < 2:
        raise FileFormatError(name, "POINT:FRAMES", f"{n} frames", "at least 2 frames")
    if n > limits.max_frames:
        raise FileFormatError(name, "POINT:FRAMES", f"{n} frames", f"at most {limits.max_frames} frames")
    labels = [str(s).strip() for s in (_param(c, "POINT", "LABELS", []) or [])]
    labels += [str(s).strip() for s in (_param(c, "POINT", "LABELS2", []) or [])]
    labels = _without_subject_prefixes(labels[: pts.shape[1]], name)
    return rate, first, n, {lab: pts[:3, i, :].T.copy() for i, lab in enumerate(labels)}


def _without_subject_prefixes(labels: list[str], name: str) -> list[str]:
    """Point labels without the subject prefix Vicon Nexus writes (``Child:RHipAngles`` → ``RHipAngles``, as the C3D
    standard's ``SUBJECTS:LABEL_PREFIXES`` describe it): any text up to a label's last colon, whether or not that
    parameter is present. A name that two subjects both carry is refused: one subject per trial."""
    out, seen = [], {}
    for lab in labels:
        prefix, sep, rest = lab.rpartition(":")
        plain = rest.strip() if sep and rest.strip() else lab
        if plain in seen and seen[plain] != prefix:
            who = sorted({seen[plain] or "(no prefix)", prefix or "(no prefix)"})
            raise FileFormatError(name, "POINT:LABELS", f"the labels of more than one subject ({', '.join(who)}: "
                                  f"both have {plain!r})", "one subject's points per trial (export each subject "
                                                            "to its own C3D)")
        seen[plain] = prefix
        out.append(plain)
    return out


def _point_signals(c, xyz: dict[str, np.ndarray], name: str,
                   limits: ReadLimits) -> tuple[dict, dict, dict]:
    """The points split into model-output angles [deg] (|value| ≤ 720), moments [N·m/kg] (``POINT:MOMENT_UNITS``,
    N·mm by default) and markers [m] (``POINT:UNITS``); other model outputs (``POINT:ANGLES``, ``MOMENTS``, powers,
    forces) are left out."""
    unit = str((_param(c, "POINT", "UNITS", ["mm"]) or ["mm"])[0]).strip()
    if unit not in _LENGTH:
        raise FileFormatError(name, "POINT:UNITS", f"unknown length unit {unit!r}", "mm, cm, m or in")
    angle_set = set(str(s).strip() for s in (_param(c, "POINT", "ANGLES", []) or []))
    moment_set = set(str(s).strip() for s in (_param(c, "POINT", "MOMENTS", []) or []))
    angles = {}
    for lab in ANGLE_LABELS:
        if lab in xyz:
            _finite(name, f"label {lab}", xyz[lab], 720.0)
            angles[lab] = xyz[lab]
    mu = str((_param(c, "POINT", "MOMENT_UNITS", ["Nmm"]) or ["Nmm"])[0]).strip()
    moments = {lab: xyz[lab] * _MOMENT.get(mu, 1e-3) for lab in MOMENT_LABELS if lab in xyz}
    skip = angle_set | moment_set | set(ANGLE_LABELS) | set(MOMENT_LABELS)
    markers = {}
    for lab, a in xyz.items():
        if lab in skip or lab.endswith(("Angles", "Angle", "Power", "Force", "Moment", "GRF")):
            continue
        _finite(name, f"label {lab}", a, limits.max_abs_value)
        markers[lab] = a * _LENGTH[unit]
    return angles, moments, markers


def _processing(c) -> dict[str, float]:
    """The numeric ``PROCESSING`` parameters (PiG's subject measurements: leg length, knee width, …), first value."""
    processing = {}
    for k, v in (c["parameters"].get("PROCESSING") or {}).items():
        val = v.get("value") if isinstance(v, dict) else None
        if val is not None and np.size(val) and np.issubdtype(np.asarray(val).dtype, np.number):
            processing[k] = float(np.atleast_1d(val)[0])
    return processing


def _joint_centres(markers: dict, processing: dict, warnings: list[str]) -> tuple[dict, dict]:
    """Each side's hip, knee, ankle (and toe marker) and where they came from, by :func:`_side_joint_centres`."""
    jc, jc_source = {}, {}
    for side in ("right", "left"):
        jc[side], jc_source[side] = _side_joint_centres(markers, processing, side, warnings)
    return jc, jc_source


def _side_joint_centres(markers: dict, processing: dict, side: str,
                        warnings: list[str]) -> tuple[dict[str, np.ndarray], str]:
    """One side's joint centres in order of trust: model outputs (``JOINT_CENTRE_LABELS``), else Plug-in Gait's
    construction (:func:`pig_joint_centres`), else the marker estimate (:func:`markers_joint_centres`, with a
    warning); the toe is the first of ``TOE``, ``MT2``, ``FM2``, ``TOO`` present."""
    s = "R" if side == "right" else "L"
    d = {}
    for joint, cands in JOINT_CENTRE_LABELS.items():
        for pat in cands:
            if pat.format(s=s) in markers:
                d[joint] = markers[pat.format(s=s)]
                break
    src = "model outputs (" + ", ".join(sorted(d)) + ")" if d else ""
    if len(d) < 3:                                   # no model outputs: Plug-in Gait's own construction
        est, how = pig_joint_centres(markers, processing, side)
        if est:
            for k, v in est.items():
                d.setdefault(k, v)
            src = how
    if len(d) < 3:                                   # no subject parameters either: a plain estimate
        est = markers_joint_centres(markers, side)
        if est:
            for k, v in est.items():
                d.setdefault(k, v)
            src = "markers: hip by Harrington et al. 2007 from LASI/RASI/LPSI/RPSI, knee and ankle the lateral " \
                  "epicondyle and malleolus markers (KNE, ANK) projected on the sagittal plane"
            warnings.append(f"{side} joint centres estimated from markers (no model outputs, no PiG subject "
                            "parameters): expect ≈ 0.1 N·m/kg more error at the hip and knee")
    for toe in (f"{s}TOE", f"{s}MT2", f"{s}FM2", f"{s}TOO"):
        if toe in markers:
            d["toe"] = markers[toe]
            break
    return d, src


def _plates(c, name: str, limits: ReadLimits, warnings: list[str]) -> tuple[list[Plate], float]:
    """The force platforms ezc3d's platform helper read (``FORCE_PLATFORM:USED`` ≤ the limit) and the analog rate."""
    arate = float(c["header"]["analogs"]["frame_rate"] or 0.0)
    used = int((_param(c, "FORCE_PLATFORM", "USED", [0]) or [0])[0] or 0)
    if used > limits.max_plates:
        raise FileFormatError(name, "FORCE_PLATFORM:USED", f"{used} plates", f"at most {limits.max_plates}")
    if used and "_platform_error" in c:
        warnings.append(f"force platforms not read: {c['_platform_error']}")
    types = list(np.atleast_1d(_param(c, "FORCE_PLATFORM", "TYPE", []) or []))
    plates = [_plate(p, k, int(types[k]) if k < len(types) else 0, name)
              for k, p in enumerate(c["data"].get("platform", []) or [])]
    return plates, arate


def _plate(p: dict, k: int, ptype: int, name: str) -> Plate:
    """One platform in SI (ezc3d gives force, centre of pressure and free moment ``Tz`` in the lab frame with their
    units): finite and of a physical size; COP and free moment set to 0 where the plate is unloaded (< 5 N), where
    ezc3d leaves them undefined."""
    Ls = _LENGTH.get(str(p.get("unit_position", "mm")), 1e-3)
    Ms = _MOMENT.get(str(p.get("unit_moment", "Nmm")), 1e-3)
    F = np.asarray(p["force"], float).T * 1.0              # ezc3d's unit_force is N (the product copies)
    cop = np.asarray(p["center_of_pressure"], float).T * Ls
    Tz = np.asarray(p["Tz"], float).T * Ms
    if not np.all(np.isfinite(F)):
        bad = int(np.argmax(~np.isfinite(F).all(1)))
        raise FileFormatError(name, f"FORCE_PLATFORM plate {k + 1} force, analog sample {bad}", "not finite",
                              "finite force-plate signals")
    idle = np.linalg.norm(F, axis=1) < 5.0               # no load: ezc3d leaves COP and free moment undefined
    for arr in (cop, Tz):
        arr[idle & ~np.isfinite(arr).all(1)] = 0.0
    for lab, arr, lim in (("force", F, 1e6), ("centre of pressure", cop, 1e4), ("free moment", Tz, 1e5)):
        if not np.all(np.isfinite(arr)):
            bad = int(np.argmax(~np.isfinite(arr).all(1)))
            raise FileFormatError(name, f"FORCE_PLATFORM plate {k + 1} {lab}, analog sample {bad}",
                                  "not finite", "finite force-plate signals")
        _finite(name, f"FORCE_PLATFORM plate {k + 1} {lab}", arr, lim)
    return Plate(k + 1, F, cop, Tz, np.asarray(p["corners"], float).T * Ls, np.asarray(p["origin"], float) * Ls, ptype)


def _events(c, name: str, warnings: list[str]) -> list[Event]:
    """The ``EVENT`` group (``LABELS``, ``CONTEXTS``, ``TIMES`` as (minutes, seconds) pairs) as foot strikes and
    foot offs per side, sorted by time; other events are reported and ignored."""
    events = []
    ev_labels = [str(s).strip().lower() for s in (_param(c, "EVENT", "LABELS", []) or [])]
    ev_ctx = [str(s).strip().lower() for s in (_param(c, "EVENT", "CONTEXTS", []) or [])]
    ev_times = np.asarray(_param(c, "EVENT", "TIMES", []) or [], float)
    if not ev_labels:
        return events
    T = ev_times.reshape(-1, 2) if ev_times.ndim == 1 else ev_times.T.reshape(-1, 2)
    if T.shape[0] < len(ev_labels):
        raise FileFormatError(name, "EVENT:TIMES", f"{T.shape[0]} times for {len(ev_labels)} labels",
                              "one (minutes, seconds) pair per event")
    for i, lab in enumerate(ev_labels):
        kind, side = _event_kind(lab, ev_ctx[i] if i < len(ev_ctx) else "")
        if kind and side:
            events.append(Event(side, kind, float(T[i, 0] * 60.0 + T[i, 1])))
        elif lab:
            warnings.append(f"EVENT {i + 1} {lab!r} (context {ev_ctx[i] if i < len(ev_ctx) else ''!r}) ignored: "
                            "not a foot strike or foot off of a known side")
    events.sort(key=lambda e: e.time_s)
    return events


def _subject_size(c, name: str) -> tuple[float | None, float | None]:
    """``PROCESSING:Bodymass`` [kg] in [1, 500] and ``Height`` [m] (Nexus stores mm), or None."""
    mass = _param(c, "PROCESSING", "Bodymass")
    mass = float(np.atleast_1d(mass)[0]) if mass is not None and np.size(mass) else None
    height = _param(c, "PROCESSING", "Height")
    height = float(np.atleast_1d(height)[0]) if height is not None and np.size(height) else None
    if height is not None and height > 3.0:
        height /= 1000.0                                   # Nexus stores mm
    if mass is not None and not 1.0 <= mass <= 500.0:
        raise FileFormatError(name, "PROCESSING:Bodymass", f"{mass:g} kg", "a body mass in [1, 500] kg")
    return mass, height
