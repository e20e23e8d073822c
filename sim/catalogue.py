"""The named sets of scenarios of `scenarios/`, each for one purpose, defined once here.

`TRACE_SCENARIOS` are the scenarios every trace check runs (`bench.trace_validation`,
`demircf coverage --ci`, tests/test_trace_scenarios.py) and `bench.radio_budget` measures;
`CAMPAIGN_SCENARIOS` are those a fault campaign (`sim.fault_campaign`, `demircf campaign`)
draws its cases from by default.
"""

from __future__ import annotations

from pathlib import Path

SCENARIO_FOLDER = Path(__file__).resolve().parent.parent / "scenarios"
"""The folder of the scenario files; a scenario's name is its file's stem."""

TRACE_SCENARIOS = (
    "reference",
    "mtrp_3x10",
    "walled_target",
    "heavy_box",
    "box_mailing",
    *(f"realrobot_s{k}" for k in range(1, 6)),
    "naval_mcm_ci",
    "pickup_delivery",
    "homeland_security",
    "meeting_box",
)
"""Every scenario at CI size (naval_mcm_ci stands for naval_mcm): each one's seed-1 trace
is checked to be a behaviour of the spec by TLC (spec/TraceDemircf.tla). In meeting_box
the radio's range cuts every pair at the start, so its trace takes the links down and
up again (`NetworkChangeLink`)."""

CAMPAIGN_SCENARIOS = (
    "reference",
    "mtrp_3x10",
    "heavy_box",
    "realrobot_s1",
    "realrobot_s2",
    "realrobot_s3",
    "realrobot_s4",
    "realrobot_s5",
    "pickup_delivery",
    "naval_mcm_ci",
)
"""The CI-sized scenarios a fault campaign draws its cases from when it is given none
(`demircf campaign` given no scenario files)."""
