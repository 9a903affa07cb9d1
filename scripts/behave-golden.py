#!/usr/bin/env python3
"""Generate tests/fixtures/behave_golden.csv: surface fire behaviour from pyrothermel (Behave C++).

Usage (pyrothermel builds from source; a virtual environment keeps it apart):

    python3 -m venv /tmp/pyro && . /tmp/pyro/bin/activate
    pip install pyrothermel==0.1.4
    python3 scripts/behave-golden.py > tests/fixtures/behave_golden.csv

The test `tests/behave_golden.rs` reads the CSV; no Python is needed at test time.

Traps handled here (see shared spec, "Fire behaviour on landscapes"):
- fuel models are built with the `us_standard` preset (its metric fuel-model setter ignores the
  heat-content units and ROS comes out ~2.33x high);
- the slope argument is in degrees in both presets: the grid is in percent and converted;
- reaction intensity is read per second and written per minute (as BehavePlus shows it);
- Behave always applies the wind limit, so the table is made with firefront's limit on;
- Behave's FM7 live woody SAV is 1500/ft; Anderson (1982) gives 1550/ft, which firefront uses, so
  FM7 is built here with 1550 to compare like with like.
- wind is given directly at midflame (mi/h): the WAF is checked separately.

`python3 scripts/behave-golden.py crown > tests/fixtures/behave_crown_golden.csv` writes the crown
fire table (Scott & Reinhardt, Behave's doCrownRunScottAndReinhardt) instead.
"""
import math
import sys

import pyrothermel
from pyrothermel import FuelModel, MoistureScenario, PyrothermelRun, units

FUELS = ["FM1", "FM2", "FM4", "FM7", "FM8", "FM10", "FM13",
         "GR1", "GR2", "GR4", "GR7", "GS2", "GS4",
         "SH2", "SH5", "SH7", "SH9", "TU1", "TU3", "TU5", "TL3", "TL8", "SB2", "SB4"]
# 1-h, 10-h, 100-h, live herbaceous, live woody, percent (Scott & Burgan's D1L1, D2L2, D3L3 sets).
MOISTURES = [(3, 4, 5, 30, 60), (6, 7, 8, 60, 90), (9, 10, 11, 90, 120)]
WINDS_MPH = [0.0, 3.0, 10.0]      # midflame
SLOPES_PCT = [0.0, 30.0, 70.0]
# (wind from, aspect) degrees clockwise from north.
DIRECTIONS = [(180.0, 180.0), (270.0, 135.0)]
# Every other standard model once more, at one moisture set, wind and slope: checks the table.
ALL_FUELS = [f"FM{i}" for i in range(1, 14)] + [
    f"{p}{i}" for p, n in [("GR", 9), ("GS", 4), ("SH", 9), ("TU", 5), ("TL", 9), ("SB", 4)] for i in range(1, n + 1)]
ONE_CASE = ((6, 7, 8, 60, 90), 5.0, 30.0, (225.0, 200.0))

FT_PER_MIN = units.SpeedUnits.FeetPerMinute
FEET = units.LengthUnits.Feet
BTU_FT_S = units.FirelineIntensityUnits.BtusPerFootPerSecond
BTU_FT2_S = units.HeatSourceAndReactionIntensityUnits.BtusPerSquareFootPerSecond


def main():
    out = sys.stdout
    out.write(f"# pyrothermel {pyrothermel_version()} (Behave C++), scripts/behave-golden.py; us_standard fuel models,\n")
    out.write("# midflame wind mi/h, slope percent (given to pyrothermel in degrees), directions deg clockwise from N;\n")
    out.write("# wind limit on (Behave always applies it); FM7 live woody SAV set to Anderson's 1550/ft (Behave: 1500).\n")
    out.write("# ros_back_ft_per_min is Behave's spread rate from the ignition point at direction_max + 180.\n")
    out.write("fuel,m1h_pct,m10h_pct,m100h_pct,mherb_pct,mwoody_pct,wind_midflame_mph,wind_from_deg,slope_pct,aspect_deg,"
              "ros_head_ft_per_min,direction_max_deg,fireline_intensity_btu_per_ft_s,flame_length_ft,"
              "reaction_intensity_btu_per_ft2_min,ros_back_ft_per_min\n")
    cases = [(code, m, wind, slope, d) for code in FUELS for m in MOISTURES for wind in WINDS_MPH
             for slope in SLOPES_PCT for d in DIRECTIONS]
    cases += [(code, *ONE_CASE) for code in ALL_FUELS if code not in FUELS]
    for code, m, wind, slope, (wind_from, aspect) in cases:
        fm = FuelModel.from_existing(code, units_preset="us_standard")
        if code == "FM7":
            fm.savr_live_woody = 1550.0
        ms = MoistureScenario(*[v / 100.0 for v in m])
        slope_deg = math.degrees(math.atan(slope / 100.0))
        run = PyrothermelRun(fm, ms, wind, units_preset="us_standard",
                             wind_input_mode="direct_midflame", wind_direction=wind_from,
                             slope=slope_deg, aspect=aspect)
        run.run_surface_fire_in_direction_of_max_spread()
        s = run._run.surface
        ros = s.getSpreadRate(FT_PER_MIN)
        direction = s.getDirectionOfMaxSpread()
        fli = s.getFirelineIntensity(BTU_FT_S)
        fl = s.getFlameLength(FEET)
        ri = run.reaction_intensity * 60.0
        run.run_surface_fire_in_direction_of_interest((direction + 180.0) % 360.0)
        back = run.spread_rate * 1.1  # chains/h -> ft/min
        out.write(f"{code},{m[0]},{m[1]},{m[2]},{m[3]},{m[4]},{wind},{wind_from},{slope},{aspect},"
                  f"{ros:.6f},{direction:.4f},{fli:.6f},{fl:.6f},{ri:.5f},{back:.6f}\n")


def pyrothermel_version():
    try:
        from importlib.metadata import version
        return version("pyrothermel")
    except Exception:
        return getattr(pyrothermel, "__version__", "unknown")


CROWN_FUELS = ["FM10", "TL8", "TU5", "SH5", "GR2", "TL3"]
CROWN_MOISTURES = [(3, 4, 5, 60, 90), (6, 7, 8, 90, 120)]
WINDS_20FT_MPH = [5.0, 15.0, 30.0]
CROWN_SLOPES_PCT = [0.0, 40.0]
# (canopy cover %, canopy height ft, canopy base height ft, bulk density kg/m3, foliar moisture %)
STANDS = [(50.0, 60.0, 3.0, 0.05, 100.0), (60.0, 60.0, 10.0, 0.15, 100.0), (70.0, 80.0, 20.0, 0.30, 120.0)]
KG_M3_PER_LB_FT3 = 16.018463


def crown():
    out = sys.stdout
    out.write(f"# pyrothermel {pyrothermel_version()} (Behave C++), scripts/behave-golden.py crown; us_standard,\n")
    out.write("# 20-ft wind mi/h from 180 deg, aspect 180, slope percent, crown ratio = (height - base) / height;\n")
    out.write("# transition_ratio = surface fireline intensity / critical; active_ratio = crown ROS / (3/CBD).\n")
    out.write("fuel,m1h_pct,m10h_pct,m100h_pct,mherb_pct,mwoody_pct,wind_20ft_mph,slope_pct,canopy_cover_pct,"
              "canopy_height_ft,canopy_base_height_ft,canopy_bulk_density_kg_per_m3,foliar_moisture_pct,"
              "surface_ros_ft_per_min,final_ros_ft_per_min,transition_ratio,active_ratio,fire_type\n")
    for code in CROWN_FUELS:
        fm = FuelModel.from_existing(code, units_preset="us_standard")
        for m in CROWN_MOISTURES:
            for (cc, h, cbh, cbd, fmc) in STANDS:
                ms = MoistureScenario(*[v / 100.0 for v in m], foliar_moisture=fmc / 100.0)
                for wind in WINDS_20FT_MPH:
                    for slope in CROWN_SLOPES_PCT:
                        slope_deg = math.degrees(math.atan(slope / 100.0))
                        run = PyrothermelRun(fm, ms, wind, units_preset="us_standard", wind_input_mode="twenty_foot",
                                             wind_direction=180.0, slope=slope_deg, aspect=180.0,
                                             canopy_cover=cc / 100.0, canopy_height=h, canopy_ratio=(h - cbh) / h,
                                             canopy_base_height=cbh, canopy_bulk_density=cbd / KG_M3_PER_LB_FT3)
                        run.run_surface_fire_in_direction_of_max_spread()
                        surface_ros = run._run.surface.getSpreadRate(FT_PER_MIN)
                        r = run.run_crown_fire_scott_and_reinhardt()
                        final = run._run.crown.getFinalSpreadRate(FT_PER_MIN)
                        out.write(f"{code},{m[0]},{m[1]},{m[2]},{m[3]},{m[4]},{wind},{slope},{cc},{h},{cbh},{cbd},{fmc},"
                                  f"{surface_ros:.6f},{final:.6f},{r['transition_ratio']:.6f},{r['active_ratio']:.6f},"
                                  f"{r['fire_type']}\n")


if __name__ == "__main__":
    if sys.argv[1:] == ["crown"]:
        crown()
    else:
        main()
