"""Regenerate the worked example of ``docs/standards.md``.

    python docs/generate_standards_example.py

Replaces the text between ``<!-- standards-example:begin -->`` and
``<!-- standards-example:end -->`` of ``docs/standards.md`` with tables computed by
:mod:`brakewave.standards`: the EN 14531-1 example of physics.md §3.5 B, two EN 14531-2
time-step variants, and the bridge to the dynamic simulation for packaged cases.
"""

from __future__ import annotations

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS.parent / "src"))  # run from a source tree without installing

import brakewave as bw  # noqa: E402
from brakewave.standards import (  # noqa: E402
    BlendedBrake,
    BrakeUnit,
    ConstantFriction,
    ElectrodynamicBrake,
    FrictionBrake,
    TimeStepUnit,
    brake_unit_force,
    mean_value_stopping,
    time_step_stopping,
)
from brakewave.standards.bridge import compare  # noqa: E402
from brakewave.standards.timestep import CAST_IRON  # noqa: E402

PAGE = DOCS / "standards.md"
BEGIN, END = "<!-- standards-example:begin -->", "<!-- standards-example:end -->"
KMH = 1 / 3.6
RESISTANCE = (3000.0, 110.0, 7.0)  # physics.md §3.5 B: Davis A [N], B [N·s/m], C [N·s²/m²]


def xmu_units() -> list[BrakeUnit]:
    """The EN 14531-1 simplified example (physics.md §2.1): 4 tread- and 4 disc-braked axles."""
    tread = brake_unit_force(
        3.8e5, 346e-4, 0.28, 0.5, 1.00, cylinder_efficiency=0.95, cylinder_spring_force=-300.0,
        rigging_ratio=5.0, rigging_efficiency=0.95, rigging_spring_force=-500.0,
    )  # fmt: skip
    disc = brake_unit_force(
        3.0e5, 324e-4, 0.35, 0.27, 0.89, cylinder_efficiency=0.98, cylinder_spring_force=-500.0,
        rigging_ratio=5.0, rigging_efficiency=0.95,
    )  # fmt: skip
    tb = BrakeUnit(tread, 0.6, 3.0, 15_000.0, 1_500.0, name="1TB")
    db = BrakeUnit(disc, 0.3, 2.0, 14_500.0, 700.0, name="1DB")
    return [tb, tb, db, db, db, db, tb, tb]


def mean_value_section() -> list[str]:
    units = xmu_units()
    lines = [
        "### EN 14531-1 mean value: the simplified annex example (physics.md §3.5 B)",
        "",
        f"F_B = {units[0].brake_force / 1e3:.2f} kN per tread-braked axle, "
        f"{units[2].brake_force / 1e3:.2f} kN per disc-braked axle, "
        f"ΣF_B = {sum(u.brake_force for u in units) / 1e3:.2f} kN, "
        f"m_dyn = {sum(u.static_mass + u.rotating_mass for u in units) / 1e3:.1f} t.",
        "",
        "| V0 [km/h] | F_Ra [N] | t_e [s] | a_e [m/s²] | s [m] | τ_req [-] | source s [m] |",
        "|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for v0, source in ((45.0, 1197), (160 * KMH, 1171), (120 * KMH, 695)):
        r = mean_value_stopping(units, v0, resistance=RESISTANCE)
        lines.append(
            f"| {v0 / KMH:.0f} | {r.mean_resistance:,.0f} | {r.equivalent_response_time:.3f} | "
            f"{r.equivalent_deceleration:.4f} | {r.stopping_distance:.1f} | "
            f"{r.required_adhesion:.3f} | {source} |"
        )
    return lines


def _ts_unit(unit: BrakeUnit, brake) -> TimeStepUnit:
    return TimeStepUnit(brake, unit.delay_time, unit.build_up_time, unit.static_mass,
                        unit.rotating_mass, unit.name)  # fmt: skip


def time_step_section() -> list[str]:
    units = xmu_units()
    friction = [_ts_unit(u, FrictionBrake(u.brake_force, 1, ConstantFriction(1.0))) for u in units]
    # choice, for illustration: an ED brake of the tread-braked axles' force up to 60 km/h and
    # constant power above, fading out below 5 km/h; blended with the tread brake (ED first)
    ed = ElectrodynamicBrake(units[0].brake_force, 60 * KMH, 5 * KMH)
    tread = FrictionBrake(units[0].brake_force, 1, ConstantFriction(1.0))
    blended = [
        _ts_unit(u, BlendedBrake(u.brake_force, ed, tread)) if u.name == "1TB" else f
        for u, f in zip(units, friction, strict=True)
    ]
    ed_only = [
        _ts_unit(u, ed) if u.name == "1TB" else f for u, f in zip(units, friction, strict=True)
    ]
    v0 = 160 * KMH
    mean = mean_value_stopping(units, v0, resistance=RESISTANCE)
    runs = {
        "time step, friction only": friction,
        "time step, ED blended with tread": blended,
        "time step, ED instead of tread": ed_only,
    }
    lines = [
        "### EN 14531-2 time step: speed-dependent forces (from 160 km/h, Δt = 0.01 s)",
        "",
        "The xMU of the example above. The ED brake (a choice, for illustration) has the "
        "tread-braked axles' force up to v2 = 60 km/h, constant power above and fades out "
        "below 5 km/h. *Blended*: the ED brake takes what it can of the tread brake's demand "
        "and the tread brake supplies the rest. *Instead*: the ED brake alone on those axles.",
        "",
        "| method | s [m] | tread-braked axles: brake energy [MJ] | of which ED [MJ] |",
        "|---|---:|---:|---:|",
        f"| mean value (EN 14531-1) | {mean.stopping_distance:.1f} | "
        f"{4 * mean.unit_brake_energy[0] / 1e6:.2f} | – |",
    ]
    for name, run in runs.items():
        r = time_step_stopping(run, v0, resistance=RESISTANCE)
        tb = [k for k, n in enumerate(r.unit_names) if n == "1TB"]
        energy = sum(r.unit_brake_energy[k] for k in tb) / 1e6
        ed_energy = sum(r.unit_electrodynamic_energy[k] for k in tb) / 1e6
        lines.append(f"| {name} | {r.stopping_distance:.1f} | {energy:.2f} | {ed_energy:.2f} |")
    lines += ["", *wagon_section()]
    return lines


def wagon_section() -> list[str]:
    """The 90 t wagon of physics.md §3.5 C, 16 cast-iron blocks at 30 kN each."""
    m_st, m_rot = 90e3, 3.6e3
    blocks = FrictionBrake(30e3, 16, CAST_IRON)
    lines = [
        "Cast-iron blocks (Karwatzki) against the constant μ_m = 0.12 of the mean-value method: "
        "the 90 t wagon of §3.5 C with 16 blocks pressed at 30 kN, t_a = 0.2 s, t_ae = 4 s.",
        "",
        "| V0 [km/h] | mean value, μ_m = 0.12: s [m] | time step, Karwatzki cast iron: s [m] |",
        "|---:|---:|---:|",
    ]
    for v_kmh in (80, 100, 120):
        mv = mean_value_stopping([BrakeUnit(16 * 30e3 * 0.12, 0.2, 4.0, m_st, m_rot)], v_kmh * KMH)
        ts = time_step_stopping([TimeStepUnit(blocks, 0.2, 4.0, m_st, m_rot)], v_kmh * KMH)
        lines.append(f"| {v_kmh} | {mv.stopping_distance:.1f} | {ts.stopping_distance:.1f} |")
    lines += [
        "",
        "At a constant 30 kN per block the cast-iron μ averages below 0.12 over these stops "
        "(μ falls from 0.26 at standstill to 0.087 at 100 km/h), and increasingly so from "
        "higher speeds: a speed-dependent friction law is what the time-step method is for.",
    ]
    return lines


def _scenarios() -> dict[str, bw.Scenario]:
    loco = bw.load_scenario("loco120-9x30t")
    command = loco.brake_command.model_copy(update={"transmission": "ep"})
    loco_ep = loco.model_copy(update={"brake_command": command, "name": "loco120-9x30t, EP"})
    names = ("coaches-10x30t-ep", "coaches-10x30t", "loco120-9x30t")
    return {n: bw.load_scenario(n) for n in names} | {"loco120-9x30t, EP": loco_ep}


def bridge_section() -> list[str]:
    comparisons = {name: compare(s) for name, s in _scenarios().items()}
    lines = [
        "### The bridge: standard calculation beside the dynamic simulation (250 km/h)",
        "",
        "| scenario | t_e [s] | a_e [m/s²] | s standard [m] | λ [%] (from 200 km/h) | τ_req [-] "
        "| s dynamic [m] | difference |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name, c in comparisons.items():
        s = c.standard
        lines.append(
            f"| {name} | {s.equivalent_response_time:.3f} | {s.equivalent_deceleration:.4f} | "
            f"{s.stopping_distance:.1f} | {c.braked_weight.value:.1f} | "
            f"{s.required_adhesion:.4f} | {c.dynamic_stopping_distance:.1f} | "
            f"{c.difference:+.2f} m ({100 * c.relative_difference:+.3f} %) |"
        )
    lines += ["", "Causes of the difference (Δs [m], dynamic − standard):", ""]
    names = [cause.name for cause in next(iter(comparisons.values())).causes]
    lines.append("| cause | " + " | ".join(comparisons) + " |")
    lines.append("|---|" + "---:|" * len(comparisons))
    for k, cause in enumerate(names):
        cells = " | ".join(f"{c.causes[k].delta:+.3f}" for c in comparisons.values())
        lines.append(f"| {cause} | {cells} |")
    return lines


def render() -> str:
    lines = [*mean_value_section(), "", *time_step_section(), "", *bridge_section(), ""]
    lines.append(
        f"brakewave {bw.__version__}, fast engine at the scenarios' tolerance. Generated by "
        "`python docs/generate_standards_example.py`."
    )
    return "\n".join(lines)


def main() -> None:
    text = PAGE.read_text()
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    PAGE.write_text(f"{head}{BEGIN}\n{render()}\n{END}{tail}")
    print(f"updated {PAGE}")


if __name__ == "__main__":
    main()
