#!/usr/bin/env python3
# Traces one headless frame of the test room with apitrace's EGL tracer and checks `apitrace dump`:
# the frame's debug groups are the passes in order, and every texture, buffer, framebuffer, vertex
# array, sampler, program and shader created is labelled, the render targets with the graph's names.
#
# `apitrace trace --api egl` alone aborts in libepoxy (libepoxy issue #283: once libGL.so.1 is
# redirected to egltrace.so, epoxy asks that library for glXGetCurrentContext, which it lacks). So
# the tracer goes in by library path instead: libEGL.so.1 is egltrace.so, and libGL.so.1 is a stub
# whose dependencies are egltrace.so (the traced GL entry points) then the real libGLX.so.0 (the
# glX query epoxy makes), with TRACE_LIBGL naming the real libGL for egltrace to forward to.
#   apitrace_frame.py EDELWEISS WORKDIR
import os, re, shutil, subprocess, sys

exe, work = sys.argv[1], sys.argv[2]
apitrace = shutil.which("apitrace")
if not apitrace:
    sys.exit("no apitrace on PATH: apt-get install apitrace")
libdir = subprocess.run(["gcc", "-print-multiarch"], capture_output=True, text=True).stdout.strip()
libdir = os.path.join("/usr/lib", libdir)
egltrace = os.path.join(libdir, "apitrace/wrappers/egltrace.so")
for f in (egltrace, os.path.join(libdir, "libGL.so.1"), os.path.join(libdir, "libGLX.so.0")):
    if not os.path.exists(f):
        sys.exit(f + " is missing (apt-get install apitrace-tracers libgl1 libglx0)")

shim = os.path.join(work, "apitrace-libs")
shutil.rmtree(shim, ignore_errors=True)
os.makedirs(shim)
os.symlink(egltrace, os.path.join(shim, "libEGL.so.1"))
src = os.path.join(shim, "stub.c")
with open(src, "w") as f:
    f.write("int edelweiss_apitrace_stub;\n")
subprocess.run(["gcc", "-shared", "-fPIC", "-o", os.path.join(shim, "libGL.so.1"), src, "-Wl,-soname,libGL.so.1",
                "-Wl,--no-as-needed", "-Wl,-rpath," + os.path.dirname(egltrace), egltrace, os.path.join(libdir, "libGLX.so.0")],
               check=True)

trace = os.path.join(work, "frame.trace")
if os.path.exists(trace):
    os.remove(trace)
env = dict(os.environ, LD_LIBRARY_PATH=shim, TRACE_LIBGL=os.path.join(libdir, "libGL.so.1"), TRACE_FILE=trace,
           EGL_PLATFORM="surfaceless")
run = subprocess.run([exe, "--headless", "--scene", "test-room", "--width", "64", "--height", "36", "frame"],
                     env=env, capture_output=True, text=True)
print(run.stdout + run.stderr)
if run.returncode != 0 or not os.path.isfile(trace):
    sys.exit("edelweiss under egltrace failed (exit %d)" % run.returncode)
dump = subprocess.run([apitrace, "dump", "--color=never", trace], capture_output=True, text=True, check=True).stdout

errors = []
groups = re.findall(r'glPushDebugGroup\(source = GL_DEBUG_SOURCE_APPLICATION, id = \d+, length = -?\d+, message = "([^"]*)"\)', dump)
expected = ["Shadow", "GBuffer", "Lighting", "Bloom", "Tonemap", "Overlay"]
if groups != expected:
    errors.append("debug groups %s, expected %s" % (groups, expected))
if dump.count("glPushDebugGroup(") != dump.count("glPopDebugGroup("):
    errors.append("unbalanced debug groups")
# A frame traced whole, not only the entry points epoxy looks up through eglGetProcAddress.
for call in ("glDrawArrays(", "glDrawElementsInstanced(", "glViewport(", "glFinish("):
    if call not in dump:
        errors.append("no %s in the trace" % call)

labels = {}  # (identifier, name) -> label
for ident, name, label in re.findall(r'glObjectLabel\(identifier = (\w+), name = (\d+), length = -?\d+, label = "([^"]*)"\)', dump):
    labels[(ident, name)] = label
kinds = {"Textures": "GL_TEXTURE", "Buffers": "GL_BUFFER", "Framebuffers": "GL_FRAMEBUFFER",
         "VertexArrays": "GL_VERTEX_ARRAY", "Samplers": "GL_SAMPLER"}
created = 0
for kind, ids in re.findall(r'glCreate(Textures|Buffers|Framebuffers|VertexArrays|Samplers)\([^)]*?(?:textures|buffers|framebuffers|arrays|samplers) = \{?&?([\d, ]+)\}?\)', dump):
    for name in re.findall(r"\d+", ids):
        created += 1
        if not labels.get((kinds[kind], name)):
            errors.append("%s %s is created without a label" % (kinds[kind], name))
for kind, name in re.findall(r'glCreate(Program|Shader)\([^)]*\) = (\d+)', dump):
    created += 1
    if not labels.get(("GL_" + kind.upper(), name)):
        errors.append("GL_%s %s is created without a label" % (kind.upper(), name))
if created == 0:
    errors.append("no glCreate* calls found in the dump")
textures = {l for (i, _), l in labels.items() if i == "GL_TEXTURE"}
for t in ["Shadow.Depth", "GBuffer.Albedo", "GBuffer.Normal", "GBuffer.Specular", "GBuffer.Depth", "Lighting.HDR",
          "Bloom.Bright", "Bloom.BlurH", "Bloom.BlurV", "Tonemap.LDR", "Overlay.LDR"]:
    if t not in textures:
        errors.append("no texture labelled " + t)
print("debug groups:", groups)
print("%d objects created, %d labels, textures: %s" % (created, len(labels), sorted(textures)))
if errors:
    sys.exit("\n".join(errors))
print("ok: %s has every pass as a debug group and every object labelled" % trace)
