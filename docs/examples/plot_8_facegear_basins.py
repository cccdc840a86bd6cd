"""
Basins of attraction at a coexistence speed
===========================================

At 5300 rpm, inside the face gear's jump window (unmodified drive, 600 N m), two period-1 motions
coexist. `basins` runs a grid of initial states (delta and its rate; the other states at 0) through
the lane kernel and labels each cell with the attractor it settles on. A 16 x 16 grid keeps this
example short; `modelgen basins` draws the same map at any size.
"""

import matplotlib.pyplot as plt

import modelgen

model = modelgen.load_model(case="unmodified")
ds = modelgen.basins(
    model,
    5300,
    600,
    grid={"delta": (0.0, 3e-4, 16), "delta_dot": (-0.1, 0.1, 16)},
    transient_periods=600,
    record_periods=32,
)
for k in ds["attractor"].values:
    a = ds.sel(attractor=k)
    print(
        f"attractor {k}: {a['kind'].item()}, basin share {a['share'].item():.2f}, "
        f"rms of delta {1e6 * a['delta_rms'].item():.2f} um"
    )

fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
delta, rate = 1e6 * ds["delta"].values, ds["delta_dot"].values
step_d, step_r = delta[1] - delta[0], rate[1] - rate[0]
extent = (delta[0] - step_d / 2, delta[-1] + step_d / 2, rate[0] - step_r / 2, rate[-1] + step_r / 2)
colours = plt.get_cmap("tab10")
image = ax.imshow(
    ds["basin"].values.T,
    origin="lower",
    extent=extent,
    aspect="auto",
    cmap=plt.matplotlib.colors.ListedColormap([colours(k) for k in ds["attractor"].values]),
    interpolation="nearest",
    vmin=-0.5,
    vmax=ds.sizes["attractor"] - 0.5,
)
ax.set_xlim(extent[:2])
ax.set_ylim(extent[2:])
ax.set_xlabel("initial delta (um)")
ax.set_ylabel("initial delta_dot (m/s)")
ax.set_title("face gear, unmodified, 600 N m, 5300 rpm")
handles = [
    plt.matplotlib.patches.Patch(color=colours(k), label=f"attractor {k} ({ds['kind'].values[k]})")
    for k in ds["attractor"].values
]
ax.legend(handles=handles, loc="upper right", fontsize="small")
plt.show()

# %%
# Each cell's own run decides its label, so the boundary between the basins is only as fine as the
# grid; `modelgen basins` (see its ``--help``) draws the same map on a finer one.
