"""`modelgen tca`: the face gear's tooth contact analysis on the command line."""

from modelgen.cli import main


def test_tca_command_prints_the_path_arm_and_series_and_writes_fig_3(tmp_path, capsys):
    assert main(["tca", "--modified", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "point contact" in out and "edge contact: none in the active cycle" in out
    assert "arm_harmonic_amplitudes = [" in out and "arm_harmonic_cos_amplitudes = [" in out
    for name in ("fig3a-contact-modified.png", "fig3b-arm-modified.png"):
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"
