"""The package runs from its source tree (analysis/paths.py): a copy of ``analysis/`` without
params/ and yade_scripts/ beside it (a non-editable pip install) stops with an error that names
the way out, instead of failing later on a missing file."""
import os

import pytest

from analysis import paths
from analysis.config import params

#: this clone's root, found from this file (tests/ sits in it), not through analysis/
CLONE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_source_tree_is_found_from_this_clone():
    for name, got, want in (("ROOT", paths.ROOT, CLONE), ("PARAMS_DIR", paths.PARAMS_DIR, os.path.join(CLONE, "params")),
                            ("YADE_SCRIPTS_DIR", paths.YADE_SCRIPTS_DIR, os.path.join(CLONE, "yade_scripts"))):
        assert os.path.samefile(got, want), "paths.%s: expected %s (this clone), got %s" % (name, want, got)
    assert params.DEFAULT_PARAMS == os.path.join(paths.PARAMS_DIR, "default.yaml"), \
        "expected the default parameters at %s, got %s" % (os.path.join(paths.PARAMS_DIR, "default.yaml"),
                                                          params.DEFAULT_PARAMS)
    assert paths.require_source_tree() is None, "this clone has params/ and yade_scripts/: no error expected"


def test_missing_source_tree_names_editable_install(monkeypatch, tmp_path):
    monkeypatch.setattr(paths, "PARAMS_DIR", str(tmp_path / "params"))
    monkeypatch.setattr(paths, "YADE_SCRIPTS_DIR", str(tmp_path / "yade_scripts"))
    with pytest.raises(paths.SourceTreeMissing) as info:
        params.load()
    text = str(info.value)
    assert "params/ and yade_scripts/ not found" in text and "pip install -e ." in text, \
        "expected the error to name both folders and 'pip install -e .', got: %s" % text
