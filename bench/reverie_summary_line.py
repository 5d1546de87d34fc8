#!/usr/bin/python3
"""One line of a REVERIE run's summary.json: python3 bench/reverie_summary_line.py NAME RUN_DIR."""
import json
import sys

name, run = sys.argv[1:3]
o = json.load(open(run + "/summary.json"))["overall"]
print(f"{name:<40} SR {100*o['sr']:.1f} OSR {100*o['osr']:.1f} SPL {100*o['spl']:.1f} "
      f"RGS {100*o['rgs']:.1f} RGSPL {100*o['rgspl']:.1f} NE {o['ne']:.2f} nDTW {100*o['ndtw']:.1f} TL {o['tl']:.2f} "
      f"({o['episodes']} episodes)")
