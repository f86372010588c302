"""cohesive-dem-calibration: physics and analysis of the two-sphere pull-off test.

Plain Python (numpy; pandas, matplotlib and pyyaml for the analysis side).  Never imports YADE:
the YADE scripts import the physics from here, so each formula has one home.
"""
__version__ = "0.1.0"
