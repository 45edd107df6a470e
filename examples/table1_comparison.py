"""Reproduce McGrath et al. (2015) Table 1 with gaitdyn: IP vs HAT RMS differences (column a) and each model vs
normative data in SD units (columns b, c), for the reference subject (1.80 m, 80 kg) at the three presets.

Run: python examples/table1_comparison.py
Normative data: Schwartz et al. (2008), typically developing CHILDREN (no adult set was available): compare shapes
and trends, not magnitudes. The velocity rows of (b, c) need COM velocities, which that set does not have.
"""

from gaitdyn.body import Subject
from gaitdyn.stance.compare import TABLE1_QUANTITIES, compare_models, compare_to_normative

PAPER_1A = {  # McGrath Table 1(a): slow, natural, fast
    "velocity_horizontal": (0.03, 0.03, 0.02), "velocity_vertical": (0.01, 0.01, 0.01),
    "grf_total_horizontal": (3.18, 3.16, 2.83), "grf_total_vertical": (1.5, 1.61, 1.57),
    "grf_gravitational_horizontal": (0.38, 0.45, 0.62), "grf_gravitational_vertical": (1.6, 1.86, 2.16),
    "grf_centripetal_horizontal": (0.26, 0.36, 0.52), "grf_centripetal_vertical": (0.9, 1.14, 1.5),
}
PRESETS = ("slow", "natural", "fast")


def table_1a(subject, label):
    results = {p: compare_models(subject, p) for p in PRESETS}
    print(f"\nTable 1(a) IP vs HAT, RMS difference — {label}")
    print(f"{'quantity':32s}{'unit':>6s}" + "".join(f"{p:>16s}" for p in PRESETS))
    for name, (unit, _) in TABLE1_QUANTITIES.items():
        cells = "".join(f"{results[p]['rows'][name]['rms']:8.3f} ({PAPER_1A[name][i]:5.2f})" for i, p in
                        enumerate(PRESETS))
        print(f"{name:32s}{unit:>6s}{cells}")
    return results


def main():
    ref = table_1a(None, "HAT inertia from Winter (I2 = 4.44 kg·m²); paper values in brackets")
    table_1a(Subject(segments={"hat": {"inertia_com_kg_m2": 19.0}}),
             "HAT inertia I2 = 19 kg·m² (only the split rows change: gravitational/centripetal)")
    print("\nTable 1(b, c) model vs Schwartz 2008 (children) mean, RMS in SD units: whole step [q1 q2 q3 q4]")
    for p in PRESETS:
        for m in ("ip", "hat"):
            n = compare_to_normative(ref[p][m])
            cells = []
            for q in ("grf_total_horizontal", "grf_total_vertical", "hip_moment"):
                w = n.rows[q]
                cells.append(f"{q}: {w['whole_step']:.2f} [{w['q1']:.2f} {w['q2']:.2f} {w['q3']:.2f} {w['q4']:.2f}]")
            print(f"  {p:8s}{m:4s}({n.speed_group}) " + "; ".join(cells))
    print("\nSummary (HAT):")
    for p in PRESETS:
        s = ref[p]["hat"].summary
        print(f"  {p:8s} θ0 = {s.initial_angle_rad:.4f} rad, θ̇0 = {s.initial_angular_velocity_rad_per_s:.4f} rad/s, "
              f"step {s.step_time_s:.4f} s, {s.walking_speed_m_per_s:.3f} m/s, mean vertical GRF "
              f"{100 * s.mean_vertical_grf_bw:.1f} %BW, peak hip moment {s.peak_hip_moment_N_m:.1f} N·m")


if __name__ == "__main__":
    main()
