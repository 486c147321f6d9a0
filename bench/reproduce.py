#!/usr/bin/python3
"""Reruns every published number sailtraj reproduces from the three seeds and writes the report.

  reproduce.py --sailtraj build/sailtraj --out-dir DIR [--out-md docs/reproduction.md]
               [--only earth-moon,pole-sitter,thesis,thesis-hybrid]

The seeds (../shared/seeds/):
- van den Oever & Heiligers (2018), Earth-Moon sail transfers: the mass budget of Table 5 and
  the 160-guess study of Fig. 13 (counts, the quickest transfer, the quickest pair; no rate
  limit, as the paper's study), every counted transfer verified by re-propagation; the default
  case's pair (guess 52, rate limit) optimised with one launch (`optimize --pair`);
- Ceriotti & McInnes (2011), the hybrid pole-sitter: Tables 1 (Isp 3200 s) and 2, each optimum
  re-propagated by `sailtraj verify` (bench/pole_sitter_tables.py runs them);
- Heiligers (2012), thesis: Table 3.1, the SEP lifetimes, the hybrid savings of Fig. 3.11, the
  maximum masses of Fig. 3.15b, Table 3.2 and Table 4.1 (docs/dgeo.md), the north-south
  pole-sitter transfers of Sec. 7.4 (docs/pole-sitter-transfer.md); and (thesis-hybrid) Fig.
  4.10's propellant-free hybrid transfer from GEO to 35 km at beta0 = 0.04 (about 1 minute).

Each row gives the seed's value, sailtraj's, the difference, whether the number was verified
independently (re-propagation; "n/a" for closed forms and marches that have nothing to
re-propagate) and the wall time of the command that produced it (single runs on this shared
machine). DIR keeps every file and log. About 7 minutes on 2 cores.
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import pole_sitter_tables  # noqa: E402  (same folder)

ROOT = pathlib.Path(__file__).resolve().parents[1]
ROWS = []


def add(seed, item, published, ours, verified, wall, digits=2, unit=""):
    """One row; `published` and `ours` numbers (or text), the difference when both are numbers."""
    if isinstance(published, (int, float)) and isinstance(ours, (int, float)):
        diff = ours - published
        rel = f" ({100 * diff / published:+.2f} %)" if published else ""
        diff_text = f"{diff:+.{digits}f}{rel}"
        ours_text = f"{ours:.{digits}f}"
    else:
        diff_text, ours_text = "", str(ours)
    ROWS.append((seed, item + (f" [{unit}]" if unit else ""), str(published), ours_text, diff_text,
                 verified, f"{wall:.1f}"))
    print(" | ".join(ROWS[-1]), flush=True)


def run(args, out_dir, name):
    """`sailtraj args...`, its output in DIR/name.log; (returncode, stdout, wall)."""
    t0 = time.monotonic()
    r = subprocess.run(args, capture_output=True, text=True)
    wall = time.monotonic() - t0
    (out_dir / f"{name}.log").write_text(r.stdout + r.stderr)
    return r.returncode, r.stdout, wall


def earth_moon(sailtraj, out):
    seed = "Earth-Moon 2018"
    code, text, wall = run([sailtraj, "mass"], out, "mass")
    rows = {m.group(1): (float(m.group(2)), float(m.group(3)))
            for m in re.finditer(r"^(\w[\w&]*)\s+([\d.]+)\s+([\d.]+)$", text, re.M)}
    for name, paper in (("Payload", 232.89), ("Structure", 181.04), ("Thermal", 30.60),
                        ("ADCS", 58.65)):
        add(seed, f"Table 5: {name}, 1160 kg spacecraft", paper, rows[name][1], "n/a", wall,
            unit="kg")
    side = re.search(r"Square sail side \[m\]\s+([\d.]+)\s+([\d.]+)", text)
    add(seed, "Table 5: square sail side", 185.71, float(side.group(2)), "n/a", wall, unit="m")
    sso = out / "sso.json"
    run([sailtraj, "sso", "--out", str(sso)], out, "sso")
    code, text, wall = run([sailtraj, "batch", "--sso", str(sso), "--jobs", "2",
                            "--no-rate-limit", "--out", str(out / "study")], out, "study")
    if code != 0:
        add(seed, "Fig. 13 study", "36 / 24 / 8", f"failed (exit {code})", "no", wall)
        return
    count = lambda label: int(re.search(label + r"\s+(\d+)", text).group(1))  # noqa: E731
    for label, paper in (("perigee-feasible", 36), ("HEO-feasible", 24),
                         ("with spacecraft 2", 8)):
        add(seed, f"Fig. 13: {label} transfers of 160 guesses", paper, count(label),
            "yes (each re-propagated)", wall, digits=0)
    q = re.search(r"quickest perigee-feasible transfer: guess (\d+), ([\d.]+) days", text)
    add(seed, f"quickest transfer (guess {q.group(1)})", 39.6, float(q.group(2)),
        "yes (re-propagated)", wall, unit="days")
    p = re.search(r"quickest pair: guess (\d+), spacecraft 1 ([\d.]+) days, spacecraft 2 "
                  r"([\d.]+) days", text)
    add(seed, f"quickest pair, spacecraft 1 (guess {p.group(1)})", 53.0, float(p.group(2)),
        "yes (re-propagated)", wall, unit="days")
    add(seed, "quickest pair, spacecraft 2", 67.8, float(p.group(3)), "yes (re-propagated)",
        wall, unit="days")
    # The default case's pair (guess 52, the paper's mission with its rate limit) optimised with
    # one launch (issue 34 goal 5, docs/optimization.md), against the paper's quickest pair with
    # the rate limit (53.1 / 67.9 days; 53.0 / 67.8 without it). `optimize` writes a file only
    # when it verifies.
    t52, sc2 = out / "transfer_52.json", out / "transfer_52_sc2.json"
    o1, o2 = out / "transfer_52_opt.json", out / "transfer_52_sc2_opt.json"
    code, _, w1 = run([sailtraj, "transfer", "--sso", str(sso), "--mission",
                       str(ROOT / "data" / "paper-mission.json"), "--guess", "52", "--out",
                       str(t52)], out, "transfer_52")
    if code == 0:
        code, _, w2 = run([sailtraj, "pair", "--sso", str(sso), "--sc1", str(t52), "--out",
                           str(sc2)], out, "pair_52")
        w1 += w2
    if code == 0:
        code, _, w3 = run([sailtraj, "optimize", str(t52), "--sso", str(sso), "--pair", str(sc2),
                           "--pair-out", str(o2), "--out", str(o1)], out, "optimize_pair_52")
        w1 += w3
    for label, paper, path in (("spacecraft 1", 53.1, o1), ("spacecraft 2", 67.9, o2)):
        item = f"default pair (guess 52, rate limit) optimised with one launch, {label}"
        if code != 0 or not path.exists():
            add(seed, item, paper, f"not converged (exit {code})", "no", w1)
            continue
        o = json.loads(path.read_text())["design"]["optimization"]
        verified = "yes (re-propagated" + (", KKT-certified)" if o["kkt_certified"]
                                           else "; not KKT-certified)")
        add(seed, item, paper, o["days_after"], verified, w1, unit="days")
    # The same study lengthening each transfer past its fold (docs/design-process.md).
    code, text, wall = run([sailtraj, "batch", "--sso", str(sso), "--jobs", "2",
                            "--no-rate-limit", "--no-pair", "--mission",
                            str(ROOT / "data" / "lengthen-mission.json"), "--out",
                            str(out / "study_lengthen")],
                           out, "study_lengthen")
    q = re.search(r"quickest perigee-feasible transfer: guess (\d+), ([\d.]+) days", text)
    if code == 0 and q:
        add(seed, f"quickest transfer, lengthened past its fold (guess {q.group(1)})", 39.6,
            float(q.group(2)), "yes (re-propagated)", wall, unit="days")


def pole_sitter(sailtraj, out):
    seed = "Pole-sitter 2011"
    for paper in pole_sitter_tables.TABLE2:
        row = pole_sitter_tables.run(sailtraj, out, f"t2_dmax{paper[1]}",
                                     ["--beta0", str(paper[0]), "--dmax", str(paper[1])])
        ok = row["converged"]
        add(seed, f"Table 2: m_f, d_max {paper[1]} AU", paper[4],
            row["final_mass_kg"] if ok else "not converged",
            ("yes" if row.get("verified") else "NO") + " (verify)", row["wall_s"], unit="kg")
    # Table 1's masses are those of Isp = 3000 s, not the 3200 s the paper states (D86: its
    # pure-SEP row is our 3200 s optimum at 2998 s); its orbits are those of either.
    for paper in pole_sitter_tables.TABLE1:
        row = pole_sitter_tables.run(sailtraj, out, f"t1_beta{paper[0]}",
                                     ["--beta0", str(paper[0]), "--isp", "3000"])
        ok = row["converged"]
        add(seed, f"Table 1: m_f, beta0 {paper[0]} (at Isp 3000 s, D86)", round(paper[4], 2),
            row["final_mass_kg"] if ok else "not converged",
            ("yes" if row.get("verified") else "NO") + " (verify)", row["wall_s"], unit="kg")
    # Table 3's w = 0 row is the unconstrained beta0 = 0.05 optimum at the stated 3200 s.
    row = pole_sitter_tables.run(sailtraj, out, "t3_w0", ["--beta0", "0.05", "--isp", "3200"])
    add(seed, "Table 3: m_f, w = 0 (beta0 0.05, Isp 3200 s)", 907.68,
        row["final_mass_kg"] if row["converged"] else "not converged",
        ("yes" if row.get("verified") else "NO") + " (verify)", row["wall_s"], unit="kg")


def thesis(sailtraj, out):
    seed = "Thesis 2012"

    def steady(name, *args):
        path = out / f"{name}.json"
        code, _, wall = run([sailtraj, "dgeo", "steady", "--quiet", "--out", str(path), *args],
                            out, name)
        if code != 0:
            raise RuntimeError(f"dgeo steady {args}: exit {code}")
        return json.loads(path.read_text()), wall

    for h, rho, pitch, acc, life in ((35, 42164.165, 0.0476, 0.1861, 3.7),
                                     (75, 42164.147, 0.1019, 0.3988, 1.7),
                                     (150, 42164.080, 0.2038, 0.7976, 0.9)):
        d, wall = steady(f"steady_h{h}", "--h-km", str(h), "--beta0", "0.01", "--days", "1")
        add(seed, f"Table 3.1: rho, h = {h} km", rho, d["orbit"]["rho_km"], "n/a", wall, 3,
            "km")
        add(seed, f"Table 3.1: pitch, h = {h} km", pitch, d["orbit"]["pitch_deg"], "n/a", wall,
            4, "deg")
        add(seed, f"Table 3.1: a, h = {h} km", acc, d["orbit"]["acceleration_mm_s2"], "n/a", wall,
            4, "mm/s^2")
        add(seed, f"Sec. 3.3: SEP lifetime, h = {h} km", life, d["summary"]["sep_lifetime_years"],
            "n/a", wall, 2, "years")
    for beta, saved, saved_switch in ((0.01, 29, 39), (0.05, 94, 129), (0.1, 130, 178),
                                      (0.2, 161, 219)):
        d, wall = steady(f"steady_b{beta}", "--beta0", str(beta))
        add(seed, f"Fig. 3.11: propellant saved in a year, beta0 {beta}", saved,
            d["summary"]["propellant_saved_kg"], "n/a", wall, 1, "kg")
        d, wall = steady(f"steady_b{beta}_switch", "--beta0", str(beta), "--seasonal-switch")
        add(seed, f"Fig. 3.11: the same with the seasonal switch, beta0 {beta}", saved_switch,
            d["summary"]["propellant_saved_kg"], "n/a", wall, 1, "kg")
    for h, beta, m0 in ((35, 0, 1075), (75, 0, 501), (150, 0, 251), (35, 0.05, 1729),
                        (150, 0.05, 316), (35, 0.2, 2912), (75, 0.2, 1020), (150, 0.2, 436)):
        d, wall = steady(f"m0_h{h}_b{beta}", "--h-km", str(h), "--beta0", str(beta),
                         "--seasonal-switch")
        add(seed, f"Fig. 3.15b: maximum m0, h = {h} km, beta0 {beta}", m0,
            d["summary"]["max_m0_kg"], "n/a", wall, 1, "kg")
    path = out / "budget.json"
    code, _, wall = run([sailtraj, "dgeo", "budget", "--json", str(path)], out, "budget")
    columns = json.loads(path.read_text())
    published = [(1075, 654.1, 166.1), (1729, 570.8, 697.9), (1729, 1064.1, 155.3),
                 (251, 37.7, 20.0), (316, 38.8, 99.2), (316, 86.8, 46.4)]
    for col, (m0, prop, pay) in zip(columns, published):
        label = (f"h = {col['h_km']:g} km, {'beta0 ' + format(col['beta0'], 'g') if col['hybrid'] else 'SEP'}"
                 f", L = {col['lifetime_years']:g} y")
        add(seed, f"Table 3.2: m0, {label}", m0, col["m0_kg"], "n/a", wall, 1, "kg")
        add(seed, f"Table 3.2: m_prop, {label}", prop, col["m_prop_kg"], "n/a", wall, 1, "kg")
        add(seed, f"Table 3.2: m_pay, {label}", pay, col["m_pay_kg"], "n/a", wall, 1, "kg")
    transfers = [("Table 4.1", "geo-to-dgeo", h, m0, 0, grams, [])
                 for h, m0, grams in ((35, 2912, 260.5), (75, 1020, 186.8), (150, 436, 184.2))]
    # Tables 4.2-4.3 with the coarser refinement of the tests (docs/dgeo.md).
    coarse = ["--objective-tolerance", "1e-4", "--switch-resolution", "1e-2"]
    transfers += [("Table 4.2", "north-to-south", h, m0, 0, grams, coarse)
                  for h, m0, grams in ((35, 2912, 2.6), (75, 1020, 0.96), (150, 436, 0.66))]
    transfers += [("Table 4.3", "parking-to-dgeo", h, m0, 0, grams, coarse)
                  for h, m0, grams in ((35, 2912, 277.8), (75, 1020, 204.0), (150, 436, 173.7))]
    transfers += [("Table 4.3", "dgeo-to-parking", 150, 436, 0, 176.2, coarse)]
    for table, kind, h, m0, keep_out, grams, extra in transfers:
        name = f"{kind}_h{h}_d{keep_out}"
        path = out / f"{name}.json"
        code, _, wall = run([sailtraj, "dgeo", "transfer", "--kind", kind, "--h-km", str(h),
                             "--m0-kg", str(m0), "--keep-out-km", str(keep_out), *extra,
                             "--quiet", "--out", str(path)], out, name)
        item = f"{table}: {kind}, h = {h} km, m0 {m0} kg, Delta d {keep_out} km"
        if code != 0:
            add(seed, item, grams, f"not converged (exit {code})", "no", wall)
            continue
        s = json.loads(path.read_text())["summary"]
        verified = (s["max_segment_error"] <= 1e-9 and s["end_position_error_km"] < 1e-3 and
                    s["second_order_certified"])
        add(seed, f"{item} (tf {s['tf_days']:.3f} d)", grams, s["propellant_g"],
            ("yes" if verified else "NO") + " (re-propagated, certified)", wall, 3, "g")
    # Ch. 7: the north-south pole-sitter transfers (SEP, w = 0 and the short one at w = 1.5;
    # docs/pole-sitter-transfer.md, where the differences are discussed).
    for window, weight, kg, days in (("short", 0, 21.9, 91.9), ("long", 0, 30.1, 239.2),
                                     ("short", 1.5, 21.9 + 16.0, 125.3)):
        name = f"ns_{window}_w{weight}"
        path = out / f"{name}.json"
        code, _, wall = run([sailtraj, "pole-sitter-transfer", "--window", window, "--weight",
                             str(weight), "--quiet", "--out", str(path)], out, name)
        item = f"Sec. 7.4: {window} north-south pole-sitter transfer, w = {weight}"
        if code != 0:
            add(seed, item, kg, f"not converged (exit {code})", "no", wall)
            continue
        s = json.loads(path.read_text())["summary"]
        verified = ("yes" if s["verified"] and s["second_order_certified"] else "NO") + \
            " (re-propagated, certified)"
        add(seed, f"{item}: propellant", kg, s["propellant_kg"], verified, wall, 2, "kg")
        add(seed, f"{item}: observation per pole", days, s["observation_days"], verified, wall,
            1, "days")


def thesis_hybrid(sailtraj, out):
    """Heiligers (2012) Fig. 4.10: the hybrid GEO to 35 km displaced-GEO transfer (winter, the
    Sun line fixed, m0 2912 kg) by continuation in beta0 from the SEP optimum; the thesis's
    claim is no SEP propellant for beta0 >= 0.04 (docs/dgeo.md, D192)."""
    seed = "Heiligers 2012"
    name = "hybrid_geo_to_dgeo_h35"
    path = out / f"{name}.json"
    code, stdout, wall = run([sailtraj, "dgeo", "transfer", "--h-km", "35", "--m0-kg", "2912",
                              "--beta0", "0.04", "--beta0-step", "0.04",
                              "--objective-tolerance", "1e-3", "--switch-resolution", "1e-2",
                              "--quiet", "--out", str(path)], out, name)
    item = "Fig. 4.10: GEO to 35 km dGEO, SEP propellant at beta0 = 0.04"
    if code != 0:
        add(seed, item, 0.0, f"not converged (exit {code})", "no", wall)
        return
    j = json.loads(path.read_text())
    vcode, _, vwall = run([sailtraj, "verify", str(path)], out, name + "_verify")
    verified = ("yes" if vcode == 0 and j["summary"]["second_order_certified"] else "NO") + \
        " (sailtraj verify, certified)"
    for step in j["continuation"]:  # the SEP start (Table 4.1's 260.5 g), then beta0 = 0.04
        start = step["beta0"] == 0
        add(seed, f"Fig. 4.10: GEO to 35 km dGEO, m0 2912 kg, SEP propellant at beta0 = "
            f"{step['beta0']:g}{' (the continuation starts from SEP)' if start else ''}"
            f" (tf {step['tf_days']:.3f} d)", 260.5 if start else 0.0, step["propellant_g"],
            "re-propagated, certified" if start else verified, wall + vwall, 3, "g")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--sailtraj", required=True)
    p.add_argument("--out-dir", required=True, type=pathlib.Path)
    p.add_argument("--out-md", type=pathlib.Path)
    p.add_argument("--only", default="earth-moon,pole-sitter,thesis,thesis-hybrid")
    a = p.parse_args()
    parts = a.only.split(",")
    unknown = set(parts) - {"earth-moon", "pole-sitter", "thesis", "thesis-hybrid"}
    if unknown:
        print(f"reproduce.py: --only: unknown part(s) {sorted(unknown)}", file=sys.stderr)
        return 2
    a.out_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    for part, fn in (("earth-moon", earth_moon), ("pole-sitter", pole_sitter),
                     ("thesis", thesis), ("thesis-hybrid", thesis_hybrid)):
        if part in parts:
            fn(a.sailtraj, a.out_dir)
    total = time.monotonic() - t0
    if a.out_md:
        md = ["# Reproduction report (`bench/reproduce.py`)", "",
              "Every published number sailtraj reproduces from the three seeds, rerun by "
              "`bench/reproduce.py --sailtraj build/sailtraj --out-dir DIR --out-md "
              "docs/reproduction.md` on this project's shared 2-core machine "
              f"({total / 60:.1f} minutes in all). The seeds' rounding is theirs; the "
              "differences and their reasons are discussed in docs/dgeo.md, docs/pole-sitter.md "
              "and docs/design-process.md. \"verified\" means checked independently by "
              "re-propagation (DOP853), and for the optimal-control results also second-order "
              "certified; \"n/a\" marks closed forms and marches that have nothing to "
              "re-propagate.", "",
              "| seed | quantity | seed value | sailtraj | difference | verified | wall [s] |",
              "|---|---|---|---|---|---|---|"]
        md += ["| " + " | ".join(r) + " |" for r in ROWS]
        a.out_md.write_text("\n".join(md) + "\n")
        print(f"reproduce.py: wrote {a.out_md}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
