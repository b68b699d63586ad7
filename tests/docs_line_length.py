"""Fails, naming each, on lines over 120 characters in docs/*.md (and on no docs at all)."""
import glob
import os
import sys

root = sys.argv[1]
files = sorted(glob.glob(os.path.join(root, "docs", "*.md")))
bad = [f"{f}:{i}: {len(line)} characters"
       for f in files
       for i, line in enumerate(open(f, encoding="utf-8").read().split("\n"), 1) if len(line) > 120]
print("\n".join(bad) if bad else f"{len(files)} files, no line over 120 characters")
sys.exit(1 if bad or not files else 0)
