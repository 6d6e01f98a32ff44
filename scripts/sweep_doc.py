"""One reader of a sweep's trials.json for the scripts (beyond_maps.py,
mismatch_table.py, beyond_tables.py): the document, refused with the calling
script's name unless it is a sweep's."""
import json
import sys

SWEEP_FORMAT = "untangle.sim_host.sweep"


def read_sweep_doc(path, tool):
    """The trials.json at `path` as a dict; exits naming `tool` if it is not a sweep's."""
    with open(path) as f:
        doc = json.load(f)
    if doc.get("format") != SWEEP_FORMAT:
        sys.exit("%s: %s is not a sweep's trials.json" % (tool, path))
    return doc
