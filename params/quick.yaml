# The CI-sized profile: the default parameters with small sweeps (see default.yaml for the
# physical values and their sources).  python -m analysis validate params/quick.yaml
extends: default.yaml
profile: quick
