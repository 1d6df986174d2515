#!/usr/bin/env python3
"""Plot the paper's figures from the files `tausynth reproduce --out DIR` writes (tausynth
reproduce runs this script itself). Each file is named by the paper's figure number:

  Figs. 2-7    bump responses (tau = 0 and 24 ms): open loop, Controller I, Controller II, and the
               re-designed Theorem 1 gain when present       -> DIR/fig02_bump_acceleration_tau0.png ...
  Figs. 8-9    J_i(tau)/J_i(0) and J_i(tau)/J_i0 (exact, with the Monte Carlo of 256e-6 m^3)
                                                             -> DIR/fig08_..., DIR/fig09_...
  Figs. 10-12  J_i(tau)/J_i(0), i = 1, 2, 3, four roughness levels by Monte Carlo, beside the exact
               curve (which does not depend on S_g(Omega0)) -> DIR/fig10_... fig12_...
  frontier     gamma_min(tau_bar) of Theorem 1 and bessel_legendre (beyond the paper)
                                                             -> DIR/frontier_gamma_tau_bar.png

Usage: scripts/plot_figures.py DIR
Needs python3-matplotlib (Debian). Exit 3 when matplotlib cannot be imported (tausynth reports it
and names the package), 2 on bad usage. Missing inputs are skipped with a note, never a crash.
"""
import csv
import os
import sys

EXIT_NO_MATPLOTLIB = 3

try:
    import matplotlib
except ImportError as e:  # an interpreter without matplotlib first on PATH: use Debian's
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    print(f"plot_figures: cannot import matplotlib ({e}): install python3-matplotlib", file=sys.stderr)
    sys.exit(EXIT_NO_MATPLOTLIB)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    head, body = rows[0], rows[1:]
    cols = {h: [] for h in head}
    for r in body:
        for h, v in zip(head, r):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(float("nan"))
    return cols


QUANTITIES = [("accel", "sprung-mass acceleration (m/s$^2$)", 1.0),
              ("susp_defl", "suspension deflection (cm)", 100.0),
              ("tyre_defl", "tyre deflection (cm)", 100.0)]
# File-name words of the quantities (fig02_bump_acceleration_tau0.png, ...).
FILE_WORDS = {"accel": "acceleration", "susp_defl": "suspension_deflection", "tyre_defl": "tyre_deflection"}
TITLE_WORDS = {"accel": "sprung mass acceleration", "susp_defl": "suspension deflection",
               "tyre_defl": "tyre deflection"}
# The paper's names of the RMS quantities, Eqs. (33)-(35).
RMS_NAMES = {"accel": "$J_1$: sprung-mass acceleration", "susp_defl": "$J_2$: suspension deflection",
             "tyre_defl": "$J_3$: tyre deflection"}
CASES = [("open_loop", "open loop", "k:"), ("controller_I", "Controller I", "b-"),
         ("controller_II", "Controller II", "r--"), ("theorem1_design", "Theorem 1 (re-designed)", "g-.")]


def plot_bump(out):
    made = []
    for tau_ms in (0, 24):
        for qi, (q, label, scale) in enumerate(QUANTITIES):
            fig_no = (2 if tau_ms == 0 else 5) + qi
            fig, ax = plt.subplots(figsize=(6, 3.6))
            any_line = False
            for case, name, style in CASES:
                path = os.path.join(out, f"bump_tau{tau_ms}ms_{case}.csv")
                if not os.path.exists(path):
                    continue
                c = read_csv(path)
                ax.plot(c["t_s"], [v * scale for v in c[q]], style, label=name, lw=1.2)
                any_line = True
            if not any_line:
                plt.close(fig)
                continue
            ax.set_xlabel("time (s)")
            ax.set_ylabel(label)
            ax.set_title(f"Fig. {fig_no}: bump response of {TITLE_WORDS[q]} ($\\tau$ = {tau_ms} ms)", fontsize=10)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
            name = os.path.join(out, f"fig{fig_no:02d}_bump_{FILE_WORDS[q]}_tau{tau_ms}.png")
            fig.tight_layout()
            fig.savefig(name, dpi=120)
            plt.close(fig)
            made.append(name)
    return made


def read_monte_carlo(out):
    """rms_ratio_monte_carlo.csv as {Sg0: columns}, or {} when absent."""
    path = os.path.join(out, "rms_ratio_monte_carlo.csv")
    if not os.path.exists(path):
        print(f"plot_figures: {path} missing, the Monte Carlo markers are skipped", file=sys.stderr)
        return {}
    c = read_csv(path)
    levels = {}
    for k, sg in enumerate(c["Sg0_m3"]):
        lv = levels.setdefault(sg, {h: [] for h in c})
        for h in c:
            lv[h].append(c[h][k])
    return levels


def plot_mc(ax, lv, column, style, label, color=None):
    tau = [t * 1e3 for t in lv["tau_s"]]
    ax.errorbar(tau, lv[column], yerr=[2 * e if e == e else 0 for e in lv[column + "_se"]], fmt=style,
                ms=4, capsize=2, label=label, color=color, lw=0.8)


def finish(ax, ylabel, title, name, ylim=(0, 3)):
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xlabel(r"time delay $\tau$ (ms)")
    ax.set_ylabel(ylabel)
    ax.set_xlim(0, 200)
    ax.set_ylim(*ylim)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=10)
    fig = ax.get_figure()
    fig.tight_layout()
    fig.savefig(name, dpi=120)
    plt.close(fig)
    return name


def plot_ratios(out):
    path = os.path.join(out, "rms_ratio_vs_tau.csv")
    if not os.path.exists(path):
        print(f"plot_figures: {path} missing, Figs. 8-12 skipped", file=sys.stderr)
        return []
    c = read_csv(path)
    mc = read_monte_carlo(out)
    paper_level = next((sg for sg in mc if abs(sg - 256e-6) < 1e-12), None)
    tau = [t * 1e3 for t in c["tau_s"]]
    made = []
    colors = {"accel": "C0", "susp_defl": "C1", "tyre_defl": "C2"}
    # J_i(tau): RMS of the closed loop at delay tau; J_i0: RMS of the open loop (no control).
    for kind, ylabel, fig_no, stem in (("ratio0", r"$J_i(\tau) / J_i(0)$", 8, "fig08_rms_ratio_to_tau0"),
                                       ("ratio_open", r"$J_i(\tau) / J_{i0}$ ($J_{i0}$: open loop)", 9,
                                        "fig09_rms_ratio_to_open_loop")):
        fig, ax = plt.subplots(figsize=(6, 3.8))
        for q, _, _ in QUANTITIES:
            ax.plot(tau, c[f"{q}_{kind}"], color=colors[q], label=RMS_NAMES[q] + ", exact")
            if paper_level is not None:
                plot_mc(ax, mc[paper_level], f"{q}_{kind}", "o", RMS_NAMES[q].split(":")[0] + r", Monte Carlo ($\pm$2 SE)", colors[q])
        finish(ax, ylabel, f"Fig. {fig_no}: random response ratio {ylabel.split(' (')[0]} vs. $\\tau$, Controller I, "
               r"$S_g(\Omega_0)$ = 256e-6 m$^3$", os.path.join(out, stem + ".png"))
        made.append(os.path.join(out, stem + ".png"))
    # Figs. 10-12: one quantity each, the four roughness levels (Monte Carlo) beside the exact curve.
    for i, (q, _, _) in enumerate(QUANTITIES):
        fig_no = 10 + i
        fig, ax = plt.subplots(figsize=(6, 3.8))
        ax.plot(tau, c[f"{q}_ratio0"], "k-", lw=1.4, label=r"exact (steady state; the same for every $S_g(\Omega_0)$)")
        for j, (sg, lv) in enumerate(sorted(mc.items())):
            plot_mc(ax, lv, f"{q}_ratio0", "os^v"[j % 4],
                    rf"Monte Carlo, $S_g(\Omega_0)$ = {sg * 1e6:.0f}e-6 m$^3$ ($\pm$2 SE)", f"C{j}")
        stem = f"fig{fig_no}_rms_ratio_{FILE_WORDS[q]}_roughness"
        finish(ax, rf"$J_{i + 1}(\tau) / J_{i + 1}(0)$",
               rf"Fig. {fig_no}: random response ratio $J_{i + 1}(\tau)/J_{i + 1}(0)$ vs. $\tau$, Controller I",
               os.path.join(out, stem + ".png"))
        made.append(os.path.join(out, stem + ".png"))
    return made


def plot_frontier(out):
    path = os.path.join(out, "frontier.csv")
    if not os.path.exists(path):
        print(f"plot_figures: {path} missing, frontier skipped", file=sys.stderr)
        return []
    c = read_csv(path)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    # The tau_bar = 0 point of the frontier is the delay-free bounded real lemma, not Theorem 1.
    t1 = [i for i, t in enumerate(c["tau_bar_s"]) if t > 0]
    brl = [i for i, t in enumerate(c["tau_bar_s"]) if t == 0]
    ax.plot([c["tau_bar_s"][i] * 1e3 for i in t1], [c["gamma_min"][i] for i in t1], "o-",
            label="Theorem 1, certified")
    if brl:
        ax.plot([0.0 for _ in brl], [c["gamma_min"][i] for i in brl], "kD",
                label=r"BRL ($\bar\tau = 0$), certified")
    if "true_hinf_max" in c:
        ax.plot([c["tau_bar_s"][i] * 1e3 for i in t1], [c["true_hinf_max"][i] for i in t1], "s--",
                label=r"Theorem 1 gain, true H$_\infty$ norm over $[0, \bar\tau]$")
    bl_path = os.path.join(out, "frontier_bessel_legendre.csv")
    if os.path.exists(bl_path):
        b = read_csv(bl_path)
        ax.plot([t * 1e3 for t in b["tau_bar_s"]], b["gamma_min"], "^-", label="bessel_legendre, certified")
        if "true_hinf_max" in b:
            ax.plot([t * 1e3 for t in b["tau_bar_s"]], b["true_hinf_max"], "v:",
                    label="bessel_legendre gain, true norm")
    ax.set_xlabel(r"$\bar\tau$ (ms)")
    ax.set_ylabel(r"$\gamma$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(r"Beyond the paper: smallest certified $\gamma$ against $\bar\tau$", fontsize=10)
    name = os.path.join(out, "frontier_gamma_tau_bar.png")
    fig.tight_layout()
    fig.savefig(name, dpi=120)
    plt.close(fig)
    return [name]


def main(argv):
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        print(__doc__, file=sys.stderr)
        return 2
    made = plot_bump(argv[1]) + plot_ratios(argv[1]) + plot_frontier(argv[1])
    for m in made:
        print(m)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
