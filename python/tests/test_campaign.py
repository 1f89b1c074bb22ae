"""Campaigns from Python: a manifest and the results of running it, as dicts."""
import subprocess

import pytest

import hexplorer
from conftest import app

pytestmark = pytest.mark.skipif("campaign" not in hexplorer.parts, reason="this build has no campaign part")

RUNS = [
    '{"id":"fwd","backend":"kinematic","duration":2,"start":"bring-up",'
    '"commands":{"vx":0.02,"vz":0,"wy":0,"heave":0},"world":{},"faults":[],"seed":1}',
    '{"id":"turn","backend":"plant","duration":1.5,"start":"standing",'
    '"commands":{"vx":0,"vz":0,"wy":0.1,"heave":0},"world":{"drive_spread":0.5},"faults":[],"seed":2}',
]


def test_manifest_runs_and_results_read_back(tmp_path):
    manifest = tmp_path / "m.jsonl"
    manifest.write_text("\n".join(RUNS) + "\n")
    runs = hexplorer.read_manifest(str(manifest))
    assert [r["id"] for r in runs] == ["fwd", "turn"]
    assert [r["line"] for r in runs] == [1, 2]
    assert runs[0]["commands"]["vx"] == 0.02 and runs[1]["world"] == {"drive_spread": 0.5}
    subprocess.run([app("HEXPLORER_CAMPAIGN_APP"), "run", str(manifest), "--out", str(tmp_path / "c"), "--jobs", "1", "--quiet",
                    "--sim", app("HEXPLORER_SIM_APP")], check=True)
    results, torn = hexplorer.read_results(str(tmp_path / "c" / "results.jsonl"))
    assert torn == 0
    by_id = {r["id"]: r for r in results}
    assert set(by_id) == {"fwd", "turn"}
    assert by_id["fwd"]["report"]["distance_m"] > 0.01  # 2 s at 2 cm/s, less the start-up
    assert by_id["turn"]["run"]["world"] == {"drive_spread": 0.5}


def test_a_bad_manifest_field_raises_with_file_line_and_field(tmp_path):
    manifest = tmp_path / "bad.jsonl"
    manifest.write_text(RUNS[0] + "\n" + RUNS[1].replace('"drive_spread":0.5', '"drive_spread":2') + "\n")
    with pytest.raises(hexplorer.Error, match=rf"{manifest}:2: field 'world.drive_spread': 2 is outside \[0, 1.5\]"):
        hexplorer.read_manifest(str(manifest))
