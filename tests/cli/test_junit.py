#!/usr/bin/env python3
"""test_junit.py FURBAKE WORKDIR: `furbake validate DIR --junit FILE.xml` read back with
Python's xml.etree.ElementTree, as CI plugins read JUnit reports. The meshes are written
here, each with the checks it fails known by construction: counts, names, classnames,
failure types and messages, warnings and errors are checked field by field."""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

FURBAKE, WORK = sys.argv[1], sys.argv[2]
failed = []


def check(cond, what):
    if not cond:
        failed.append(what)
        print("FAIL:", what)


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def obj(vts, faces, vs=((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0))):
    lines = ["v %g %g %g" % v for v in vs] + ["vt %g %g" % t for t in vts]
    lines += ["f " + " ".join(("%d/%d" % (i, t)) if vts else str(i) for i, t in f) for f in faces]
    return "\n".join(lines) + "\n"


def furbake(*args):
    return subprocess.run([FURBAKE, "validate", *args, "-q"], capture_output=True, text=True)


shutil.rmtree(WORK, ignore_errors=True)
meshes = os.path.join(WORK, "meshes")
quad = [((1, 1), (2, 2), (3, 3)), ((1, 1), (3, 3), (4, 4))]
# A unit quad with its own UVs: nothing to say beyond info.
write(os.path.join(meshes, "good.obj"), obj([(0, 0), (1, 0), (1, 1), (0, 1)], quad))
# Its UVs one tile to the right: a warning (a whole-tile shift brings them in), no error.
write(os.path.join(meshes, "shifted.obj"), obj([(1, 0), (2, 0), (2, 1), (1, 1)], quad))
# The same quad under a name XML must escape.
write(os.path.join(meshes, "sub", "a&b <\"c\">.obj"), obj([(0, 0), (1, 0), (1, 1), (0, 1)], quad))
# Both triangles on the same UV triangle (overlap), which also straddles u = 1 (outside
# [0,1], no whole-tile shift brings it in): two failing checks.
write(os.path.join(meshes, "bad_uv.obj"),
      obj([(0.5, 0), (1.5, 0), (1.5, 1)], [((1, 1), (2, 2), (3, 3)), ((1, 1), (3, 2), (4, 3))]))
# No UVs at all.
write(os.path.join(meshes, "sub", "no_uv.obj"), obj([], [((1, 0), (2, 0), (3, 0))]))
# Vertices, no face: nothing to check, the mesh's content is at fault (a failure, not an error).
write(os.path.join(meshes, "empty.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n")
# Not JSON: the file cannot be read (an <error>).
write(os.path.join(meshes, "broken.gltf"), "{ this is not json")

# name -> (result, set of failure types); result: pass | failure | error
expected = {
    "good.obj": ("pass", set()),
    "shifted.obj": ("pass", set()),
    "sub/a&b <\"c\">.obj": ("pass", set()),
    "bad_uv.obj": ("failure", {"uv.overlap", "uv.outside_unfixable"}),
    "sub/no_uv.obj": ("failure", {"uv.missing"}),
    "empty.obj": ("failure", {"empty"}),
    "broken.gltf": ("error", {"format"}),
}

report = os.path.join(WORK, "report.xml")
r = furbake(meshes, "--junit", report)
check(r.returncode == 3, "exit status 3 (an unreadable mesh), got %d: %s" % (r.returncode, r.stderr))
root = ET.parse(report).getroot()
check(root.tag == "testsuites", "root <testsuites>, got <%s>" % root.tag)
suites = root.findall("testsuite")
check(len(suites) == 1, "one <testsuite>, got %d" % len(suites))
suite = suites[0]
cases = suite.findall("testcase")
n_fail = sum(1 for v in expected.values() if v[0] == "failure")
n_err = sum(1 for v in expected.values() if v[0] == "error")
for el in (root, suite):
    check(el.get("name") == "furbake validate", "<%s name> %r" % (el.tag, el.get("name")))
    check(el.get("tests") == str(len(expected)), "<%s tests> %r" % (el.tag, el.get("tests")))
    check(el.get("failures") == str(n_fail), "<%s failures> %r, want %d" % (el.tag, el.get("failures"), n_fail))
    check(el.get("errors") == str(n_err), "<%s errors> %r, want %d" % (el.tag, el.get("errors"), n_err))
    check(el.get("skipped") == "0", "<%s skipped> %r" % (el.tag, el.get("skipped")))
    total = sum(float(c.get("time")) for c in cases)
    check(abs(float(el.get("time")) - total) < 1e-5 * (1 + len(cases)),
          "<%s time> %s is the sum of the testcases' %g" % (el.tag, el.get("time"), total))

names = {}
for c in cases:
    name = c.get("name")
    check(name.startswith(meshes + "/"), "testcase name %r is the mesh's path" % name)
    names[name[len(meshes) + 1:]] = c
check(sorted(names) == sorted(expected), "testcase names %s, want %s" % (sorted(names), sorted(expected)))
for rel, (result, types) in expected.items():
    c = names.get(rel)
    if c is None:
        continue
    check(c.get("classname") == "furbake.validate", "%s classname %r" % (rel, c.get("classname")))
    check(float(c.get("time")) >= 0, "%s time %r" % (rel, c.get("time")))
    fails, errs = c.findall("failure"), c.findall("error")
    got = fails if result == "failure" else errs
    other = errs if result == "failure" else fails
    if result == "pass":
        check(not fails and not errs, "%s passes: no <failure>, no <error>" % rel)
        continue
    check(not other, "%s: only <%s> elements" % (rel, "failure" if result == "failure" else "error"))
    check({e.get("type") for e in got} == types and len(got) == len(types),
          "%s: %s types %s, want %s" % (rel, result, [e.get("type") for e in got], sorted(types)))
    for e in got:
        msg = e.get("message") or ""
        check(msg.startswith(e.get("type") + ": ") and len(msg) > len(e.get("type")) + 3,
              "%s: message %r names its check" % (rel, msg))
        check((e.text or "") in msg and e.text, "%s: body %r is the message's text" % (rel, e.text))
# Warnings go to system-out, one line each; a mesh without any has none.
out = names["shifted.obj"].findtext("system-out") or ""
check(out.startswith("warning uv.outside_fixable: ") and out.count("\n") == 1,
      "shifted.obj system-out is its one warning: %r" % out)
for rel in ("good.obj", "broken.gltf", "bad_uv.obj"):
    check(names[rel].find("system-out") is None, "%s: no system-out" % rel)

# Without the unreadable file: exit 1 (failures), no errors.
os.remove(os.path.join(meshes, "broken.gltf"))
r = furbake(meshes, "--junit", report)
check(r.returncode == 1, "exit 1 without the unreadable mesh, got %d" % r.returncode)
root = ET.parse(report).getroot()
check(root.get("tests") == str(len(expected) - 1) and root.get("errors") == "0" and
      root.get("failures") == str(n_fail), "counts without broken.gltf: %s" % root.attrib)

# Outputs never destroy inputs: --junit naming a mesh is refused (exit 2), the mesh intact.
good = os.path.join(meshes, "good.obj")
before = open(good, "rb").read()
r = furbake(meshes, "--junit", good)
check(r.returncode == 2 and "--junit" in r.stderr, "--junit MESH refused with 2: %d %s" % (r.returncode, r.stderr))
check(open(good, "rb").read() == before, "the mesh --junit named is unchanged")
r = furbake(good, "--json", "-", "--junit", "-")
check(r.returncode == 2, "--json - --junit - refused with 2, got %d" % r.returncode)
# A report that cannot be written: exit 3 naming it, nothing left under its name.
bad = os.path.join(WORK, "no-such-dir", "r.xml")
r = furbake(good, "--junit", bad)
check(r.returncode == 3 and bad in r.stderr, "unwritable --junit: 3 naming it, got %d %s" % (r.returncode, r.stderr))
# A single mesh to stdout: one testcase.
r = furbake(good, "--junit", "-")
root = ET.fromstring(r.stdout)
check(r.returncode == 0 and root.get("tests") == "1" and root.find("testsuite/testcase").get("name") == good,
      "one mesh to stdout: %d %s" % (r.returncode, r.stdout[:200]))

if failed:
    print("%d check(s) failed" % len(failed))
    sys.exit(1)
print("test_junit: all checks passed")
