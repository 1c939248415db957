"""The identification's figure: the posterior over damage case and rate, and the measured
modes against the most probable hypothesis's families (compute separate from plotting:
this module only draws an :class:`railbridge.identify.api.Identification`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from railbridge.identify.quasistatic import LOWPASS_HZ, signals
from railbridge.outputs import atomic_path

__all__ = ["posterior_figure", "quasi_static_figure"]


def posterior_figure(ident, path: Path) -> Path:
    """Two panels: p(case, rate | data) as an image (the intact mass in the title) and the
    measured (f, ζ) of every mode over the families of the verdict's hypothesis."""
    from matplotlib.figure import Figure

    post, tab, v = ident.posterior, ident.table, ident.verdict
    fig = Figure(figsize=(11, 4.2), layout="constrained")
    ax0, ax1 = fig.subplots(1, 2)
    p = post.probability[:, 1:]
    im = ax0.imshow(
        p,
        aspect="auto",
        origin="lower",
        cmap="viridis",
        extent=(post.rates[1] * 100, post.rates[-1] * 100, 0.5, len(post.cases) + 0.5),
    )
    ax0.set_yticks(range(1, len(post.cases) + 1), [f"#{c}" for c in post.cases])
    ax0.set_xlabel("damage rate (%)")
    ax0.set_ylabel("damage case")
    ax0.set_title(f"posterior (P intact = {post.intact:.3f})")
    fig.colorbar(im, ax=ax0, label="probability")
    ci, ri = ident.best()
    f, z = tab.frequency_Hz[ci, ri], 100 * tab.damping_ratio[ci, ri]
    label = (
        "no evidence, shown intact"
        if v.no_evidence is not None
        else "intact"
        if v.intact
        else f"#{post.cases[ci]} at {post.rates[ri]:.0%}"
    )
    ax1.scatter(f, z, marker="s", s=60, facecolors="none", edgecolors="C0", label=f"model, {label}")
    for fi, zi, name in zip(f, z, tab.families, strict=True):
        ax1.annotate(name, (fi, zi), textcoords="offset points", xytext=(4, 4), fontsize=7)
    fm = [m.frequency_Hz for m in ident.modes]
    zm = [100 * m.damping_ratio for m in ident.modes]
    ax1.scatter(fm, zm, marker="x", color="C3", label="measured (ERA)")
    ax1.set_xlabel("frequency (Hz)")
    ax1.set_ylabel("damping ratio (%)")
    ax1.set_title("modes of the free decay")
    ax1.legend(fontsize=8)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110)
    return path


def quasi_static_figure(ident, path: Path) -> Path:
    """One panel per displacement or force channel: the low-passed measured signal over the
    passage, the intact prediction and the verdict's hypothesis (scaled by its s)."""
    from matplotlib.figure import Figure

    qs = ident.quasi_static
    ci, ri = ident.best()
    label = (
        "intact"
        if ident.verdict.intact
        else (f"#{ident.table.cases[ci]} at {ident.table.rates[ri]:.0%}")
    )
    t_all = ident.measurement.time_s
    w = qs.passage.window(t_all)
    fitted = signals(qs.model, qs.passage, t_all, ident.table.spring_stiffness[ci, ri])[:, w]
    fitted = fitted * float(qs.scale[ci, ri])
    n = len(qs.channels)
    cols = min(n, 3)
    rows = -(-n // cols)
    fig = Figure(figsize=(4.2 * cols, 2.8 * rows), layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    t = qs.features.time_s
    for i, ch in enumerate(qs.channels):
        ax = axes[i]
        unit = "kN" if ch.kind == "force" else "mm"
        k = 1e-3 if ch.kind == "force" else 1e3
        ax.plot(t, k * qs.features.measured[i], color="C3", lw=1.2, label="measured")
        ax.plot(t, k * qs.features.template[i], color="0.5", lw=1.0, ls="--", label="intact")
        ax.plot(t, k * fitted[i], color="C0", lw=1.0, label=label)
        ax.set_title(f"{ch.label}: a = {qs.features.amplitude[i]:.3f}", fontsize=8)
        ax.set_xlabel("time (s)", fontsize=8)
        ax.set_ylabel(unit, fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in axes[n:]:
        ax.set_visible(False)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"quasi-static response (low-passed at {LOWPASS_HZ:g} Hz)", fontsize=9)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110)
    return path
