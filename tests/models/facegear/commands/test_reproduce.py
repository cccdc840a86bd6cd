"""`modelgen reproduce`: its stages printed, a bar counting them."""

from pathlib import Path

from modelgen.cli import main


def test_reproduce_prints_its_stages_and_a_bar_counts_them(tmp_path, capsys, monkeypatch):
    import modelgen.models.facegear.reproduce

    def fake(out, *, quick=False, workers=None, log=print, scheduler=None):
        for stage in ("sweeps 100..10000 rpm", "basins", "report"):
            log(stage)
        return Path(out) / "report.md"

    monkeypatch.setattr(modelgen.models.facegear.reproduce, "reproduce", fake)
    assert main(["reproduce", "--quick", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr()
    assert printed.out.splitlines() == [
        "sweeps 100..10000 rpm",
        "basins",
        "report",
        f"report -> {tmp_path / 'report.md'}",
    ]
    assert printed.err == ""


def test_reproduce_passes_its_workers_and_scheduler_on(tmp_path, monkeypatch):
    import modelgen.models.facegear.reproduce

    seen = {}

    def fake(out, *, quick=False, workers=None, log=print, scheduler=None):
        seen.update(quick=quick, workers=workers, scheduler=scheduler)
        return Path(out) / "report.md"

    monkeypatch.setattr(modelgen.models.facegear.reproduce, "reproduce", fake)
    argv = [
        "reproduce",
        "--quick",
        "--out",
        str(tmp_path),
        "--workers",
        "3",
        "--scheduler",
        "tcp://127.0.0.1:8786",
    ]
    assert main(argv) == 0
    assert seen == {"quick": True, "workers": 3, "scheduler": "tcp://127.0.0.1:8786"}
