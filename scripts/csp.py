#!/usr/bin/env python3
"""Trunk post-build hook: put the SHA-256 of every inline <script> of the staged
index.html into its Content-Security-Policy, so the page runs under
script-src 'self' 'wasm-unsafe-eval' with no 'unsafe-inline'."""
import base64
import hashlib
import os
import re
import sys

staging = os.environ.get("TRUNK_STAGING_DIR") or (sys.argv[1] if len(sys.argv) > 1 else "dist")
path = os.path.join(staging, "index.html")
with open(path, encoding="utf-8") as f:
    html = f.read()

hashes = []
for m in re.finditer(r"<script(?![^>]*\bsrc=)[^>]*>(.*?)</script>", html, re.S):
    digest = hashlib.sha256(m.group(1).encode("utf-8")).digest()
    hashes.append("'sha256-%s'" % base64.b64encode(digest).decode())

def add(match):
    policy = match.group(2)
    policy = re.sub(r"script-src ([^;]*)", lambda s: "script-src " + " ".join([s.group(1).strip()] + hashes), policy, count=1)
    return match.group(1) + policy + match.group(3)

new = re.sub(r'(<meta http-equiv="Content-Security-Policy" content=")([^"]*)(")', add, html, count=1)
if new == html and hashes:
    sys.exit("csp.py: no Content-Security-Policy meta tag to extend")
with open(path, "w", encoding="utf-8") as f:
    f.write(new)
print("csp.py: %d inline script hash(es) added" % len(hashes))
