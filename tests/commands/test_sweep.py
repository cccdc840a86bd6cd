"""`modelgen sweep`: the NetCDF and the map, a refused grid, any generated model, a complete store."""

import numpy as np

from modelgen.cli import main


def test_sweep_command_writes_netcdf_and_the_map(tmp_path, capsys):
    import xarray as xr

    out, png = tmp_path / "s.nc", tmp_path / "map.png"
    assert (
        main(
            [
                "sweep",
                "--torque",
                "600",
                "--rpm",
                "7000:8000:3",
                "--case",
                "1",
                "--direction",
                "both",
                "--transient",
                "20",
                "--record",
                "4",
                "--workers",
                "1",
                "--out",
                str(out),
                "--plot",
                str(png),
            ]
        )
        == 0
    )
    ds = xr.load_dataset(out, engine="scipy")
    assert ds.sizes == {"direction": 2, "speed": 3, "period": 4, "state": 10}
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "6 speeds done" in capsys.readouterr().out


def test_sweep_command_refuses_a_bad_speed_grid(capsys):
    assert main(["sweep", "--torque", "600", "--rpm", "100..200", "--out", "x.nc"]) == 2
    assert "start:stop:count" in capsys.readouterr().err


def test_sweep_and_simulate_take_any_generated_model(tmp_path):
    import xarray as xr

    out = tmp_path / "spur.nc"
    assert (
        main(
            [
                "sweep",
                "--model",
                "spur",
                "--rpm",
                "0.8:1.0:5",
                "--torque",
                "0.1",
                "--transient",
                "50",
                "--record",
                "10",
                "--out",
                str(out),
                "--workers",
                "1",
            ]
        )
        == 0
    )
    with xr.open_dataset(out) as ds:
        assert ds["speed"].attrs["long_name"].endswith("(Omega)") and ds.attrs["load_parameter"] == "F_m"
        assert ds.sizes["speed"] == 5 and not ds["diverged"].any()
    assert (
        main(
            [
                "simulate",
                "--model",
                "spur",
                "--rpm",
                "0.85",
                "--torque",
                "0.1",
                "--transient",
                "50",
                "--record",
                "10",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    assert (tmp_path / "simulate-0.85Omega-0.1F_m.png").exists()
    assert not (
        tmp_path / "simulate-0.85Omega-0.1F_m.csv"
    ).exists()  # the CSV of every sample is opt-in (--csv)
    # the 8DOF drive keeps full coordinates: its mesh deflection is an output, not a state
    assert (
        main(
            [
                "simulate",
                "--model",
                "facegear8",
                "--rpm",
                "3000",
                "--torque",
                "600",
                "--transient",
                "20",
                "--record",
                "3",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    assert (tmp_path / "simulate-3000rpm-600Nm-case1.png").stat().st_size > 10_000
    out8 = tmp_path / "eight.nc"
    assert (
        main(
            [
                "sweep",
                "--model",
                "facegear8",
                "--rpm",
                "3000:3100:2",
                "--torque",
                "600",
                "--transient",
                "10",
                "--record",
                "3",
                "--workers",
                "1",
                "--out",
                str(out8),
                "--plot",
                str(tmp_path / "eight.png"),
            ]
        )
        == 0
    )
    with xr.open_dataset(out8) as ds:  # its map plots the mesh deflection at the Poincaré points, not a state
        assert ds["poincare_deflection"].shape == (2, 3) and np.all(ds["poincare_deflection"].values > 1e-4)
    assert (tmp_path / "eight.png").stat().st_size > 10_000


def test_sweep_says_a_store_is_already_complete_and_names_the_argument_that_differs(tmp_path, capsys):
    out = tmp_path / "s.nc"
    argv = ["sweep", "--model", "spur", "--speed", "0.8,0.9", "--load", "0.1", "--transient", "20"]
    argv += ["--record", "4", "--workers", "1", "--out", str(out)]
    assert main(argv) == 0
    first = capsys.readouterr()
    assert "2 speeds done" in first.out and "already complete" not in first.err
    assert main(argv) == 0
    again = capsys.readouterr()
    assert (
        again.err.strip()
        == f"modelgen: store {out} is already complete (the same sweep): read, nothing computed"
    )
    assert again.out.startswith(f"2 speeds read from {out}")
    assert main([*argv[:-4], "--record", "8", *argv[-4:]]) == 2
    err = capsys.readouterr().err
    assert (
        "holds a different sweep: its record_periods (4 in the store, 8 now) differs" in err
        and err.count("\n") == 1
    )
