"""`modelgen regenerate`: a model file named as a shipped model needs --out."""

from modelgen.cli import main


def test_regenerate_of_a_file_named_as_a_shipped_model_needs_out(tmp_path, capsys):
    from modelgen.regenerate import MODELS_DIR

    copy = tmp_path / "spur.toml"
    copy.write_text((MODELS_DIR / "spur" / "model.toml").read_text())
    assert main(["regenerate", "--model", str(copy)]) == 2
    assert "is refused without --out: it names its model 'spur', a shipped model" in capsys.readouterr().err
    assert main(["regenerate", "--model", str(copy), "--out", str(tmp_path / "gen")]) == 0
    assert (tmp_path / "gen" / "spur" / "model.json").is_file()
