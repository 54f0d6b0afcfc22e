#!/usr/bin/env python3
"""dofnet's designed generator matrices: runs `anisamp design-net` for N = 2^m (the exact
Owen-scrambled variance against Sobol' on the exact defocus panel, docs/net-design.md), keeps
each report in out/net-design/m<M>.json (reused unless --force or the settings changed), and
writes

  src/samplers/dofnet_designed.cpp   the tables dofnet ships (`matrices=designed`, and `auto`
                                     where a table exists) for the sizes given in --ship
  docs/net-design-tables.md          per N: the panel's ratios to Sobol' of the shipped seed,
                                     the start and the design, and the walk's counts

Usage: scripts/design_dofnet.py [--m 8,9,10,11,12,13] [--ship 8,9,...] [--keep 14,15] [--iterations K]
       [--restarts 8] [--start-seeds S] [--seed W] [--net-t 1|2] [--temperature 0.0005] [--sharpness A] [--force]

--keep M,... keeps the shipped tables of those sizes, and their rows and sections of
net-design-tables.md, as the run before wrote them: a checkout has none of the reports the
tables were made from (out/ is local), so this is how one size is redesigned without remaking
the others.
(repository root, after a build. The 12- and 13-level energies of the panel's 2D factors take
about 10 minutes the first time; out/net-design/energies keeps them for the next run. The walks
on 2 cores, 2026-12-24: m = 8..10 22-82 s each from the seeded searches; m = 11, 12, 13 one walk
with row adds each from a committed start (DEFAULT_STAGES), 208 s, 242 s, 462 s; m = 14 three
walks, 2224 s; m = 15 and 16 walks among (1,m,4)-nets, 601 s and 775 s; then at m = 8..15 the
occluder walk (two at m = 14), 83-331 s each, 594 s at m = 14. Each size's last report, whose
rows dofnet ships, is committed as docs/designs/dofnet-N-occluders.json.) Rebuild afterwards:
the shipped tables are source.
"""
import argparse, datetime, json, math, os, subprocess, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rates  # noqa: E402  (cpu_model, write_generated_doc)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.environ.get("ANISAMP", os.path.join(ROOT, "build", "anisamp"))
OUT = os.path.join(ROOT, "out", "net-design")
TABLE = os.path.join(ROOT, "src", "samplers", "dofnet_designed.cpp")
DOC = os.path.join(ROOT, "docs", "net-design-tables.md")


# Steps of each walk, and the score's sharpness, per m when not given: larger nets take longer
# to settle (at m = 12, 200000 steps left a checker pixel at 1.03x Sobol', 600000 reached 0.94x;
# at m = 13, 400000 steps at sharpness 24 left it at 1.02x and a guard at 1.22x, 800000 at 48
# gave 1.005x and 1.00x). At m = 15, 16 the walks keep a 4D t of 1 (DEFAULT_NET_T below), where
# about 6 % of the moves are valid and 400000 steps moved the score by 1e-4 at most: the starts
# decide, and 400000 is plenty.
DEFAULT_ITERATIONS = {12: 600000, 13: 800000, 14: 800000, 15: 400000, 16: 400000}
DEFAULT_SHARPNESS = {13: 48, 14: 48, 15: 48, 16: 48}

# The walks of each design, per m, when not one walk from the seeded searches: each later walk
# starts every restart from the walk before's design with the next seed (`design-net --start`),
# and a stage's keys override the per-m defaults below (a command-line value overrides both).
# At m = 13 the table before the row adds (below) was two such walks: the first 800000 steps left
# a checker pixel at 1.005x Sobol'; one refining walk met the criteria (worst 0.969). At m = 14
# a walk among (1,m,4)-nets from 96 start seeds (score -0.0650) and then 800000 steps with
# t <= 2 (-0.0837 after 200000, -0.1261 after 600000 more) beat every t <= 2 walk from the
# seeded searches (-0.1164; docs/net-design.md, "(1,m,4)-nets").
# At m = 11, 12, 13 one walk with row adds (`design-net --row-add-share`, half the moves) from the
# table shipped before (committed as docs/designs/dofnet-N-before-row-adds.json; how that one
# was made: its section in `git log -p docs/net-design-tables.md`) went further than flips and
# redraws could: at 2048 score -0.0779 -> -0.0917 with row adds, -0.0787 without (200000 steps,
# seed 7 both); at 4096 -0.0887 -> -0.1294 in 100000 steps, -0.1011 without; at 8192 -0.0628 ->
# -0.0848 (in-wedge worst 0.969 -> 0.940, guards 1.069 -> 1.018). At 256, 512 and 1024 the
# row-add walks scored better only by giving up the blob pixel (0.22 -> 0.43 at 256) or by less
# than 0.01 (-0.1333 -> -0.1431 at 512, -0.1113 -> -0.1137 at 1024), so those tables stay.
# A stage's "start" (first stage only) is a committed report to walk from, "seed" its walk seed.
def before_row_adds(m, iterations):
    return [{"start": f"docs/designs/dofnet-{1 << m}-before-row-adds.json", "row_add_share": 0.5,
             "iterations": iterations, "seed": 7}]


# At m = 8..15 a last walk scores the occluder stand-ins too (`design-net --occluder-terms`,
# docs/net-design.md "Occluders"): the tables designed on the panel alone lost to Sobol' on them
# at 8 of those 9 sizes (up to 1.37x), and nothing else in the panel sees an occluder. At 65536
# the (1,m,4)-net already beats Sobol' on all three, so that table stays.
# At m = 11 the walk's default seed (2) left the blob with its edge in YV at 1.007x Sobol'; seed 7
# met the criteria (worst 0.966). At m = 14 one such walk left the checker occluder at 1.025x
# (still improving: 144 improvements in 200000 steps), so a second one follows it.
# At m = 15 a walk among (1,m,4)-nets with the occluder terms moved nothing in 200000 steps (score
# 0.2120, the blob with its edge in XU at 1.28x), so there, as at every m, the occluder walk keeps
# t <= 2 (dofnet's requirement), here from the (1,m,4)-net as m = 14's walks do.
def then_occluders(stages, seed=None):
    walk = {"occluders": True, "iterations": 200000, "row_add_share": 0.5, "net_t": 2}
    return stages + [dict(walk, seed=seed) if seed else walk]


DEFAULT_STAGES = {8: then_occluders([{}]), 9: then_occluders([{}]), 10: then_occluders([{}]),
                  11: then_occluders(before_row_adds(11, 200000), seed=7), 12: then_occluders(before_row_adds(12, 100000)),
                  13: then_occluders(before_row_adds(13, 200000)),
                  14: then_occluders(then_occluders([{"net_t": 1, "iterations": 100000, "start_seeds": 96},
                                                     {"net_t": 2, "iterations": 200000}, {"net_t": 2, "iterations": 600000}])),
                  15: then_occluders([{}])}
# The 4D net's largest t the walk keeps, per m (design-net --net-t; 2 is dofnet's requirement).
# (1,m,4)-nets move the smooth textures' 4D variance one level sum up (docs/net-design.md,
# "(1,m,4)-nets"): at m = 15, 16 they score better than every t <= 2 design (at 65536 also than
# the one from 256 start seeds, docs/designs/dofnet-65536-seeds256.json); at m = 13, 14 they give
# up the checker pixels (1.2x at 8192, 0.99x at 16384), and the t <= 2 designs score better.
# Their seeded searches are slower, and many run out of budget (at m = 16, 9 of 16 free ones and
# all 16 with xy=sobol; the reports' skipped_starts), so 16 start seeds.
DEFAULT_NET_T = {15: 1, 16: 1}
DEFAULT_START_SEEDS = {15: 16, 16: 16}


def among(net_t, before=" among "):
    """The docs' words for a walk's 4D t: "" at dofnet's own 2, else e.g. " among (1,m,4)-nets"."""
    return "" if net_t == 2 else f"{before}({net_t},m,4)-nets"


def stage_setting(m, a, stage, key, per_m, fallback):
    """A walk setting: the command line's value, else the stage's, else the per-m default, else fallback."""
    given = getattr(a, key)
    if given:
        return given
    return stage.get(key, per_m.get(m, fallback))


def run_walk(m, a, path, seed, stage, start=None):
    """One design-net walk into path (reused unless --force or its settings changed)."""
    its = stage_setting(m, a, stage, "iterations", DEFAULT_ITERATIONS, 200000)
    seeds = stage_setting(m, a, stage, "start_seeds", DEFAULT_START_SEEDS, 64)
    net_t = stage_setting(m, a, stage, "net_t", DEFAULT_NET_T, 2)
    sharp = stage_setting(m, a, stage, "sharpness", DEFAULT_SHARPNESS, 24)
    row_adds = stage.get("row_add_share", 0)
    settings = {"iterations": its, "restarts": a.restarts, "start_seeds": seeds, "seed": seed,
                "temperature": a.temperature, "sharpness": sharp}
    if start:
        settings["start"] = os.path.relpath(start, ROOT)
    if net_t != 2:  # absent at 2, so reports made before --net-t keep their settings
        settings["net_t"] = net_t
    if row_adds:  # absent at 0, likewise
        settings["row_add_share"] = row_adds
    occluders = stage.get("occluders", False)
    if occluders:  # absent without, likewise
        settings["occluders"] = True
    if os.path.exists(path) and not a.force:
        with open(path) as f:
            report = json.load(f)
        if report.get("settings") == settings:
            return report
    cmd = [EXE, "design-net", "-n", str(1 << m), "--iterations", str(its), "--restarts", str(a.restarts),
           "--start-seeds", str(seeds), "--seed", str(seed), "--temperature", str(a.temperature),
           "--sharpness", str(sharp), "--energies-cache", os.path.relpath(os.path.join(OUT, "energies"), ROOT),
           "-q", "-o", path + ".run"]
    if start:
        cmd += ["--start", os.path.relpath(start, ROOT)]
    if net_t != 2:
        cmd += ["--net-t", str(net_t)]
    if row_adds:
        cmd += ["--row-add-share", str(row_adds)]
    if occluders:
        cmd += ["--occluder-terms"]
    print("running " + " ".join(cmd[1:]), file=sys.stderr)
    t0 = time.time()
    subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT)
    with open(path + ".run") as f:
        report = json.load(f)
    report["settings"] = settings
    report["wall_seconds"] = time.time() - t0
    with open(path + ".tmp", "w") as f:
        json.dump(report, f, indent=1)
    os.replace(path + ".tmp", path)
    os.remove(path + ".run")
    return report


def design(m, a):
    """The design for 2^m points: the walks of DEFAULT_STAGES[m] (one from the seeded searches
    where none are given), each from the one before; out/net-design/m<M>.json is the last (its
    wall_seconds the sum)."""
    stages = DEFAULT_STAGES.get(m, [{}])
    # Walk k's seed: --seed + k, else its stage's "seed", else 1 + k.
    seed_of = lambda k: a.seed + k if a.seed else stages[k].get("seed", 1 + k)
    # A first stage may start from a committed report (docs/designs/) instead of the seeded searches.
    first_start = os.path.join(ROOT, stages[0]["start"]) if "start" in stages[0] else None
    if len(stages) == 1:
        return run_walk(m, a, os.path.join(OUT, f"m{m}.json"), seed_of(0), stages[0], first_start)
    path = os.path.join(OUT, f"m{m}-walk0.json")
    first = report = run_walk(m, a, path, seed_of(0), stages[0], first_start)
    seconds = report["wall_seconds"]
    for index in range(1, len(stages)):
        start, path = path, os.path.join(OUT, f"m{m}-walk{index}.json")
        report = run_walk(m, a, path, seed_of(index), stages[index], start)
        seconds += report["wall_seconds"]
    report = dict(report, wall_seconds=seconds, walks=len(stages),
                  first_walk={"start": first["start"], "score": first["score"], "net_t": first.get("net_t", 2)})
    with open(os.path.join(OUT, f"m{m}.json.tmp"), "w") as f:
        json.dump(report, f, indent=1)
    os.replace(os.path.join(OUT, f"m{m}.json.tmp"), os.path.join(OUT, f"m{m}.json"))
    return report


def kept_table_blocks(path):
    """{m: lines} of each table in an earlier dofnet_designed.cpp (its '// N = ' comment to '}},')."""
    blocks, current = {}, None
    with open(path) as f:
        for line in f.read().split("\n"):
            if line.startswith("      // N = "):
                current = [line]
            elif current is not None:
                current.append(line)
                if len(current) == 2:
                    m = int(line.strip().lstrip("{").split(",")[0])
                if line == "      }},":
                    blocks[m], current = current, None
    return blocks


def kept_doc_parts(path):
    """({N: summary row}, {N: section lines}) of an earlier net-design-tables.md."""
    rows, sections, current = {}, {}, None
    with open(path) as f:
        for line in f.read().split("\n"):
            if line.startswith("#### N = "):
                current = int(line.split()[3])
                sections[current] = []
            if current is not None:
                sections[current].append(line)
            elif line.startswith("| ") and line.split("|")[1].strip().isdigit():
                rows[int(line.split("|")[1])] = line
    return rows, sections


def table_source(reports, kept_blocks, ship, command):
    lines = ["// dofnet's designed generator matrices (samplers/dofnet.h), written by",
             "// scripts/design_dofnet.py from `anisamp design-net` reports; do not edit by hand.",
             f"// {command}",
             "// Rows: [dimension x, y, u, v][row r]: row r of the matrix as an m-bit mask over index digits.",
             "#include <map>", "", '#include "samplers/dofnet.h"', "", "namespace anisamp {", "", "namespace {", "",
             "const std::map<int, GeneratorMatrices>& designedTables() {",
             "  static const std::map<int, GeneratorMatrices> tables = {"]
    for m in ship:
        if m in kept_blocks:
            lines += kept_blocks[m]
            continue
        r = reports[m]
        if "first_walk" in r:
            lines.append(f"      // N = {1 << m}: from {r['first_walk']['start']} in {r['walks']} walks, score "
                         f"{r['first_walk']['score']['start']:.4g} -> {r['score']['designed']:.4g}")
        else:
            lines.append(f"      // N = {1 << m}: from {r['start']}, score {r['score']['start']:.4g} -> {r['score']['designed']:.4g}")
        lines.append(f"      {{{m}, {{")
        for row in r["rows"]:
            lines.append("          {" + ", ".join(f"0x{v:x}u" for v in row) + "},")
        lines.append("      }},")
    lines += ["  };", "  return tables;", "}", "", "}  // namespace", "",
              "const GeneratorMatrices* designedDofNetMatrices(int m) {",
              "  const auto it = designedTables().find(m);",
              "  return it == designedTables().end() ? nullptr : &it->second;", "}", "",
              "std::vector<int> designedDofNetSizes() {", "  std::vector<int> sizes;",
              "  for (const auto& entry : designedTables()) sizes.push_back(entry.first);", "  return sizes;", "}", "",
              "}  // namespace anisamp"]
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--m", default="8,9,10,11,12,13", help="sizes (m) to design (or reuse out/net-design/m<M>.json)")
    ap.add_argument("--keep", default="", help="sizes (m) whose shipped table and docs section stay as they are")
    ap.add_argument("--ship", default=None, help="sizes (m) whose designs dofnet ships (default: every --m and --keep)")
    ap.add_argument("--iterations", type=int, default=0, help="steps per walk (default: 200000, more from m = 12: DEFAULT_ITERATIONS, DEFAULT_STAGES)")
    ap.add_argument("--restarts", type=int, default=8)
    ap.add_argument("--temperature", type=float, default=0.0005)
    ap.add_argument("--sharpness", type=float, default=0, help="of the score (default: 24, 48 from m = 13)")
    ap.add_argument("--start-seeds", type=int, default=0, help="seeded starts searched (default: 64; 96 at m = 14, 16 at m = 15, 16)")
    ap.add_argument("--seed", type=int, default=0, help="the first walk's seed, the next walks' one more each (default: 1)")
    ap.add_argument("--net-t", type=int, default=0, choices=[1, 2],
                    help="the 4D net's largest t (design-net --net-t; default 2, dofnet's requirement; 1 at m = 15, 16 and in m = 14's first walk)")
    ap.add_argument("--force", action="store_true")
    a = ap.parse_args()
    ms = [int(x) for x in a.m.split(",")] if a.m else []
    keep = [int(x) for x in a.keep.split(",")] if a.keep else []
    ship = [int(x) for x in a.ship.split(",")] if a.ship else sorted(ms + keep)
    if set(ms) & set(keep):
        sys.exit(f"design_dofnet.py: --m and --keep share {sorted(set(ms) & set(keep))}")
    kept_blocks = {m: lines for m, lines in kept_table_blocks(TABLE).items() if m in keep}
    kept_rows, kept_sections = kept_doc_parts(DOC) if keep else ({}, {})
    for m in keep:
        missing = [what for what, there in (("src/samplers/dofnet_designed.cpp", m in kept_blocks or m not in ship),
                                            ("docs/net-design-tables.md", 1 << m in kept_rows and 1 << m in kept_sections))
                   if not there]
        if missing:
            sys.exit(f"design_dofnet.py: --keep {m}: no table for N = {1 << m} in {' or '.join(missing)}")
    os.makedirs(OUT, exist_ok=True)
    reports = {m: design(m, a) for m in sorted(set(ms + ship) - set(keep))}
    command = (f"scripts/design_dofnet.py --m {','.join(map(str, ms))} --ship {','.join(map(str, ship))}"
               + (f" --keep {','.join(map(str, keep))}" if keep else "")
               + (f" --iterations {a.iterations}" if a.iterations else "") + (f" --sharpness {a.sharpness}" if a.sharpness else "")
               + f" --restarts {a.restarts}" + (f" --start-seeds {a.start_seeds}" if a.start_seeds else "")
               + (f" --seed {a.seed}" if a.seed else "") + (f" --net-t {a.net_t}" if a.net_t else "")
               + f" --temperature {a.temperature}")
    with open(TABLE + ".tmp", "w") as f:
        f.write(table_source(reports, kept_blocks, ship, command))
    os.replace(TABLE + ".tmp", TABLE)
    print("wrote " + TABLE, file=sys.stderr)

    lines = ["# dofnet's designed matrices, per N (generated)", "",
             f"Generated by `{command}` on {datetime.date.today().isoformat()}, {rates.cpu_model()}, "
             f"{os.cpu_count()} cores" + (f" (the rows and sections of N = {', '.join(str(1 << m) for m in keep)} are kept as the run "
                                          "before wrote them: `git log docs/net-design-tables.md` says when)" if keep else "")
             + ". A cell is the exact Owen-scrambled variance against Owen-scrambled Sobol' "
             "(below 1: better); `seeded` is the seed dofnet used before the designs (`matrices=seeded`, what auto was), "
             "`start` the best-scoring seeded search, `designed` the walk's result. In-wedge terms must be below 1, "
             "the others at most 1.2 (issue #11).", ""]
    lines += ["| N | start | in-wedge worst: seeded / designed | in-wedge geometric mean: seeded / designed | "
              "elsewhere worst: seeded / designed | criteria met: seeded / designed |", "|---|---|---|---|---|---|"]
    shown = sorted(ms + keep)
    for m in shown:
        if m in keep:
            lines.append(kept_rows[1 << m])
            continue
        r = reports[m]
        inside = [t for t in r["terms"] if t["improve"]]
        others = [t for t in r["terms"] if not t["improve"]]
        worst = lambda ts, k: max(t[k] for t in ts)
        geo = lambda ts, k: math.exp(sum(math.log(t[k]) for t in ts) / len(ts))
        met = lambda k: worst(inside, k) < 1 and worst(others, k) <= 1.2
        if "first_walk" in r:
            start = f"`{r['first_walk']['start']}` ({r['walks']} walks{among(r['first_walk'].get('net_t', 2), ', the first among ')})"
        else:
            start = f"`{r['start']}`"
        start += among(r.get("net_t", 2), ", walked among ")
        if r["walk"].get("row_add_share"):
            start += f", walked with row adds (`--row-add-share {r['walk']['row_add_share']}`)"
        if r.get("occluder_terms"):
            start += ", the last walk with the occluder terms (`--occluder-terms`)"
        lines.append(f"| {1 << m} | {start} | {worst(inside, 'shipped_ratio'):.4g} / {worst(inside, 'designed_ratio'):.4g} | "
                     f"{geo(inside, 'shipped_ratio'):.3g} / {geo(inside, 'designed_ratio'):.3g} | "
                     f"{worst(others, 'shipped_ratio'):.4g} / {worst(others, 'designed_ratio'):.4g} | "
                     f"{'yes' if met('shipped_ratio') else 'no'} / {'yes' if met('designed_ratio') else 'no'} |")
    lines.append("")
    for m in shown:
        if m in keep:
            section = kept_sections[1 << m]
            while section and section[-1] == "":
                section = section[:-1]
            lines += section + [""]
            continue
        r = reports[m]
        walks = ""
        if "first_walk" in r:
            fw = r["first_walk"]
            walks = (f"{r['walks']} walks: the first from {fw['start']}"
                     + among(fw.get("net_t", 2)) + f" (score {fw['score']['start']:.4g} -> "
                     f"{fw['score']['designed']:.4g}, criteria {'met' if fw['score']['meets_criteria'] else 'not met'}), "
                     "each next one from the design before it; the last: ")
        lines += [f"#### N = {1 << m}" + (" (shipped)" if m in ship else " (not shipped)"), "",
                  walks + (f"a walk{among(r['net_t'])} (`--net-t {r['net_t']}`); " if r.get("net_t", 2) != 2 else "")
                  + (f"a walk with row adds (`--row-add-share {r['walk']['row_add_share']}`); "
                     if r["walk"].get("row_add_share") else "")
                  + ("scored with the occluder terms (`--occluder-terms`); " if r.get("occluder_terms") else "")
                  + f"start {r['start']}; score {r['score']['start']:.4g} -> {r['score']['designed']:.4g}; criteria met: "
                  f"start {'yes' if r['score']['start_meets_criteria'] else 'no'}, design "
                  f"{'yes' if r['score']['meets_criteria'] else 'no'}; walk {r['walk']['valid']} valid of "
                  f"{r['walk']['proposals']} moves, {r['walk']['accepted']} accepted; {r['wall_seconds']:.0f} s "
                  "in all (the panel's energies from out/net-design/energies where cached, the walks' time otherwise).", "",
                  "| group | term | Sobol' Var | seeded | start | designed |", "|---|---|---|---|---|---|"]
        for t in r["terms"]:
            lines.append(f"| {t['group']} | {t['label']} | {t['sobol_variance']:.4g} | {t['shipped_ratio']:.3g} | "
                         f"{t['start_ratio']:.3g} | {t['designed_ratio']:.3g} |")
        lines.append("")
    rates.write_generated_doc(DOC, lines)


if __name__ == "__main__":
    main()
