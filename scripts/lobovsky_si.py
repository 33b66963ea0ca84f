#!/usr/bin/python3
"""validation/lobovsky2014/lobovsky2014_H300_sensor*.csv (t*, p*) -> si/sensor*.csv (t [s], p [Pa]).

The SI copies are what cases/lobovsky_2d.toml's [[measure.point]] tables name as their
`reference`, so that `gridsph plot RUN_DIR` draws the experiment over the sensors:
t = t* sqrt(H/g), p = p* rho g H, with H = 0.3 m, g = 9.81 m/s^2, rho = 1000 kg/m^3 (the case's).
"""
import csv
import math
import os

H, G, RHO = 0.3, 9.81, 1000.0
HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "validation", "lobovsky2014")

for sensor in ("sensor1_3mm", "sensor3_30mm", "sensor4_80mm"):
    with open(os.path.join(HERE, f"lobovsky2014_H300_{sensor}.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(HERE, "si", f"{sensor}.csv"), "w") as f:
        f.write("t,p\n")
        for r in rows:
            t = float(r["t_star"]) * math.sqrt(H / G)
            p = float(r["p_star"]) * RHO * G * H
            f.write(f"{t:.6g},{p:.6g}\n")
    print(f"si/{sensor}.csv: {len(rows)} rows")
