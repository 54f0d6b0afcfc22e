#!/usr/bin/env python3
"""Checks that the documentation stands alone in a clone: every relative link in README.md and
docs/*.md names a file of the repository (inside it, not in a sibling checkout), every image
exists, and every page under docs/ that a source comment or script cites exists. Prints each broken reference; exit 1 if
any. Usage: scripts/check_links.py [REPO_ROOT]  (the CTest test Docs.LinksResolve runs it)
"""
import glob, os, re, sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
broken = []
link = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
pages = [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "docs", "*.md")))
for page in pages:
    text = open(page, encoding="utf-8").read()
    text = re.sub(r"```.*?```", "", text, flags=re.S)  # code blocks hold commands, not links
    for target in link.findall(text):
        if re.match(r"^[a-z]+://", target) or target.startswith("#") or target.startswith("mailto:"):
            continue
        path = os.path.normpath(os.path.join(os.path.dirname(page), target.split("#")[0]))
        rel = os.path.relpath(page, root)
        if not (path == root or path.startswith(root + os.sep)):
            broken.append("%s: link %s leaves the repository" % (rel, target))
        elif not os.path.exists(path):
            broken.append("%s: link %s names no file" % (rel, target))
cited = re.compile(r"\b(docs/[A-Za-z0-9_.-]+\.md)\b")
for pattern in ("src/**/*.[hc]*", "targets/**/*.[hc]*", "optimizers/**/*.[hc]*", "scripts/*", "tests/*.cpp", "bench/*.cpp"):
    for f in glob.glob(os.path.join(root, pattern), recursive=True):
        if not os.path.isfile(f):
            continue
        for n, line in enumerate(open(f, encoding="utf-8", errors="replace"), 1):
            for doc in cited.findall(line):
                if not os.path.exists(os.path.join(root, doc)):
                    broken.append("%s:%d: cites %s, which does not exist" % (os.path.relpath(f, root), n, doc))
            if "../" + "shared/" in line:
                broken.append("%s:%d: cites the sibling checkout 'shared', which a clone does not hold" % (os.path.relpath(f, root), n))
for b in broken:
    print(b)
print("check_links: %d pages, %d broken references" % (len(pages), len(broken)))
sys.exit(1 if broken else 0)
