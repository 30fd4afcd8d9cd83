"""The counted campaign on a Dask ``distributed`` LocalCluster gives the bytes of the local run.

Every task draws its systems from seeds of its own indices (``campaign.tasks``), and the parts
are merged in task order by the serial rule, so neither the backend, nor the number of workers,
nor how the draws are cut into tasks can change CAMPAIGN.json."""
import json

import pytest

from replication import campaign
from replication.families import FAMILIES
from replication.parallel import executor

COUNT, COUNT_SPECIAL = 3, 4


def dumps(res) -> str:
    return json.dumps(res, indent=1, sort_keys=True, allow_nan=False)


@pytest.fixture(scope="module")
def local():
    return dumps(campaign.run(COUNT, COUNT_SPECIAL))


def test_a_two_worker_local_cluster_gives_the_local_bytes(local):
    """Tasks of 2 draws on the cluster (a counterexample tie may span two of them) against one task
    per family here."""
    assert len(campaign.tasks(COUNT, COUNT_SPECIAL, 2)) > len(campaign.tasks(COUNT, COUNT_SPECIAL))
    with executor(local_cluster=2) as ex:
        assert type(ex).__name__ == "ClientExecutor"
        on_cluster = dumps(campaign.run(COUNT, COUNT_SPECIAL, executor=ex, chunk=2))
    assert on_cluster == local


def test_the_cli_names_the_missing_extra_and_the_tasks_cover_every_draw(monkeypatch, capsys):
    todo = campaign.tasks(7, 5, chunk=3)
    fams = [t for t in todo if t[0] == "family"]
    assert sum(t[4] - t[3] for t in fams) == 7 * sum(len(FAMILIES[kind].constructions) for kind in campaign.KINDS)
    import builtins

    real_import = builtins.__import__

    def no_distributed(name, *a, **k):
        if name == "distributed":
            raise ImportError("no distributed here")
        return real_import(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", no_distributed)
    assert campaign.main(["--local-cluster", "2", "--count", "1", "--count-special", "0", "--out", "x.json"]) == 2
    assert "pip install .[distributed]" in capsys.readouterr().err
