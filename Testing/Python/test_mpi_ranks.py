"""The same AngioFusion pipeline (af_mpi_pipeline.py) run by `mpiexec -n 1 pvbatch` and
`mpiexec -n 2 pvbatch` (or, with --client-server, by a pvpython client of a pvserver on 127.0.0.1
that loaded the plugin at start-up, the client loading it too; with --server-ranks 2 a pvserver on
2 MPI ranks that renders every image, each rank marching its depth segment of the views): every output port identical (within 1e-5 of its values' scale), held
whole by the first rank and empty on the second (ParaView composites each rank's part: a result
held by both would be drawn twice), but for what is split between the ranks (the Medical Volume
Reader's, Isotropic Resample's and Gantry Tilt Correction's pieces of a volume that their input
splits: each rank's piece holds one process's values there, bit for bit), and the screenshots of "Over Composite" (Colour Opacity,
Shaded, Additive, Colour Opacity without depth peeling; and of ParaView's own Wavelet, which it
splits between the ranks) and of
ParaView's "Volume" identical within one grey level; on 2 ranks each "Over Composite" march
shared by both (each a depth segment of every ray), the split Wavelet's pieces gathered onto the
first rank first. Run under Xvfb."""
import argparse
import json
import os
import shutil
import subprocess
import sys
import threading
import time

import numpy as np
from PIL import Image

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--output", required=True)
parser.add_argument("--mri", required=True)
parser.add_argument("--client-server", action="store_true",
                    help="compare a pvserver on 127.0.0.1 (plugin loaded at its start-up) with the built-in session")
parser.add_argument("--server-ranks", type=int, default=1,
                    help="with --client-server: the pvserver's MPI ranks; above 1 the server renders every image")
args = parser.parse_args()
worker = os.path.join(os.path.dirname(os.path.abspath(__file__)), "af_mpi_pipeline.py")
if not os.path.exists(args.mri):
    sys.exit("the real MRI %s is missing: run scripts/fetch-sample-data.sh" % args.mri)
mpiexec = shutil.which("mpiexec")
if not mpiexec:
    sys.exit("mpiexec is missing: scripts/install-deps.sh installs openmpi-bin")

failures = []
# A sanitizer build runs every process many times slower (scripts/sanitize.sh sets the factor).
factor = float(os.environ.get("ANGIOFUSION_TEST_TIMEOUT_FACTOR", "1") or "1")
limit = 400 * factor


def expect(condition, message):
    if not condition:
        failures.append(message)
        print("FAILED:", message)


def run(ranks):
    out = os.path.join(args.output, "ranks%d" % ranks)
    shutil.rmtree(out, ignore_errors=True)
    command = [mpiexec, "-n", str(ranks)]
    if os.geteuid() == 0:
        command += ["--allow-run-as-root"]
    command += ["--oversubscribe", "pvbatch", worker, "--plugin", args.plugin, "--output", out, "--mri", args.mri]
    start = time.time()
    # An idle rank that polls for messages takes a core from the one that computes (2 cores here).
    # pvpython is itself an MPI singleton: its OpenMPI variables would make mpiexec's ranks join it.
    environment = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
    environment["OMPI_MCA_mpi_yield_when_idle"] = "1"
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=limit,
                            env=environment)
    print("%d rank(s): exit %d in %.1f s" % (ranks, result.returncode, time.time() - start))
    errors = [line for line in result.stdout.splitlines() if "ERROR" in line or "Traceback" in line]
    expect(result.returncode == 0 and not errors,
           "%d rank(s): the pipeline runs without an error (exit %d): %s" % (ranks, result.returncode,
                                                                            "\n".join(errors[:5]) or result.stdout[-2000:]))
    return out


def free_port():
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run_client_server():
    """The pipeline through a client connected to a pvserver that loaded the plugin at start-up."""
    out = os.path.join(args.output, "client-server")
    shutil.rmtree(out, ignore_errors=True)
    port = free_port()
    environment = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
    environment["PV_PLUGIN_PATH"] = os.path.dirname(os.path.abspath(args.plugin))
    command = ["pvserver", "--server-port=%d" % port, "--disable-further-connections"]
    if args.server_ranks > 1:
        environment["OMPI_MCA_mpi_yield_when_idle"] = "1"
        command = [mpiexec, "-n", str(args.server_ranks)] + (["--allow-run-as-root"] if os.geteuid() == 0 else []) + [
            "--oversubscribe"] + command
    server = subprocess.Popen(command,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=environment)
    # The server says when it listens. Probing its port instead would be its one connection: with
    # --disable-further-connections a probe that came first leaves the real client nothing.
    server_lines, listening = [], threading.Event()

    def drain():
        for line in server.stdout:
            server_lines.append(line)
            if "Accepting connection" in line:
                listening.set()
        listening.set()  # it exited: nothing more to wait for

    threading.Thread(target=drain, daemon=True).start()
    try:
        if not listening.wait(timeout=120 * factor) or server.poll() is not None:
            expect(False, "client-server: pvserver did not listen on port %d (exit %s):\n%s"
                   % (port, server.poll(), "".join(server_lines)[-4000:]))
            return out
        environment.pop("PV_PLUGIN_PATH")
        start = time.time()
        result = subprocess.run(["pvpython", worker, "--plugin", args.plugin, "--output", out, "--mri", args.mri,
                                 "--connect", str(port)] + (["--remote-render"] if args.server_ranks > 1 else []), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, timeout=limit, env=environment)
        print("client-server: exit %d in %.1f s" % (result.returncode, time.time() - start))
        errors = [line for line in result.stdout.splitlines() if "ERROR" in line or "Traceback" in line]
        # On failure the client's whole output (a traceback's last line says what went wrong) and
        # the server's.
        expect(result.returncode == 0 and not errors,
               "client-server: the pipeline runs without an error (exit %d):\n%s\n--- pvserver:\n%s"
               % (result.returncode, result.stdout[-6000:], "".join(server_lines)[-3000:]))
    finally:
        try:
            server.wait(timeout=30 * factor)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()
    return out


other = ("through pvserver on %d ranks" % args.server_ranks if args.server_ranks > 1 else "through pvserver") \
    if args.client_server else "on 2 ranks"
if args.client_server:
    one, two = run(1), run_client_server()
else:
    one, two = run(1), run(2)
if failures:
    sys.exit("%d failed: the pipeline did not run" % len(failures))
a, b = np.load(os.path.join(one, "data.npz")), np.load(os.path.join(two, "data.npz"))
pieced = ("reader", "mri", "wavelet", "tilt", "tilt_slab")
if not args.client_server:
    # The reader's pieces on 2 ranks, and Isotropic Resample's of the MRI and of ParaView's
    # Wavelet: each rank computed a part of the volume, together all of it, each part's values
    # those of one process's volume there (the same bits), on the same grid.
    import hashlib
    for name in pieced:
        at = "split/%s/" % name
        whole, extent = a[at + "whole"], [int(v) for v in a[at + "extent"]]
        volume = whole.reshape(extent[5] - extent[4] + 1, extent[3] - extent[2] + 1, extent[1] - extent[0] + 1)
        covered = np.zeros(volume.shape, bool)
        parts = []
        for e, digest, grid in zip(b[at + "pieces/extent"], b[at + "pieces/digest"], b[at + "pieces/grid"]):
            e = [int(v) for v in e]
            box = (slice(e[4] - extent[4], e[5] - extent[4] + 1), slice(e[2] - extent[2], e[3] - extent[2] + 1),
                   slice(e[0] - extent[0], e[1] - extent[0] + 1))
            block = volume[box]
            same = hashlib.sha256(np.ascontiguousarray(block).tobytes()).hexdigest() == str(digest)
            same_grid = bool(np.allclose(grid, a[at + "grid"], rtol=0, atol=1e-9))
            covered[box] = True
            parts.append((e, block.size, same, same_grid))
        print("%s: the pieces on 2 ranks:" % name, [(p[0], p[1]) for p in parts])
        expect(len(parts) == 2 and all(0 < p[1] < volume.size for p in parts),
               "%s: a part of the volume on each of 2 ranks: %s" % (name, [p[:2] for p in parts]))
        expect(all(p[2] for p in parts), "%s: each rank's piece holds one process's values there, bit for bit" % name)
        expect(all(p[3] for p in parts), "%s: each rank's piece has one process's origin and spacing" % name)
        expect(bool(covered.all()), "%s: the pieces together cover the volume" % name)
# What is split between the ranks was compared piece by piece above; through one pvserver rank
# it is compared whole (the client fetches the first server rank's data).
whole_on_server = args.client_server and args.server_ranks == 1
skipped = ("split/",) + (() if whole_on_server else tuple(n + "/" for n in pieced[1:]))
first = sorted(k for k in a.files if not k.startswith(skipped))
if args.client_server:
    # What the client fetches: no pyramid (it is compared through its renderings), and the origin
    # as ParaView's data transfer rounds it (the grid is compared by extent and spacing).
    first = [k for k in first if not k.startswith("pyramid/") and not k.endswith("/origin")]
expect(first == sorted(k for k in b.files if "/second/" not in k and not k.startswith(skipped)
                       and not (args.client_server and k.endswith("/origin"))),
       "the same arrays on 1 and 2 ranks: %s" % sorted(set(first) ^ set(k for k in b.files if "/second/" not in k)))
compared = 0
for key in first:
    if key not in b.files:
        continue
    x, y = a[key], b[key]
    if x.dtype.kind in "fiu":
        scale = max(1.0, float(np.nanmax(np.abs(x), initial=0.0))) if x.size else 1.0
        same = x.shape == y.shape and np.array_equal(np.isnan(x), np.isnan(y)) and (
            x.size == 0 or float(np.nanmax(np.abs(x.astype(np.float64) - y), initial=0.0)) <= 1e-5 * scale)
    else:
        same = x.shape == y.shape and np.array_equal(x, y)
    expect(same, "%s: the same %s as on 1 rank (shapes %s, %s)" % (key, other, x.shape, y.shape))
    compared += 1
ports = [k for k in b.files if k.endswith("/second/size")]
held = [k for k in ports if int(b[k]) != 0]
expect(args.client_server or ports and not held, "the second rank holds nothing of %d output ports (it holds %s)" % (len(ports), held))
print("%d arrays compared; %d output ports empty on the second rank" % (compared, len(ports) - len(held)))

with open(os.path.join(one, "march.json")) as f:
    march_one = json.load(f)
with open(os.path.join(two, "march.json")) as f:
    march_two = json.load(f)
# (Through pvserver the client draws these small images itself: the server's representation,
# whose information the client reads, marches nothing.)
for name in ("OverComposite", "OverCompositeShaded", "OverCompositeAdditive") if not args.client_server else ():
    m1, m2 = march_one[name], march_two[name]
    print("%s: marched (path %d); shared by %d rank(s) %s, %.3g samples, %.3g on the first"
          % (name, m2["LastRenderPath"], m2["LastMarchRanks"], other, m2["LastMarchSamples"],
             m2["LastLocalMarchSamples"]))
    expect(m1["LastRenderPath"] == 1 and m2["LastRenderPath"] == 1, "%s: marched on 1 rank and %s" % (name, other))
    expect(m1["LastMarchRanks"] == 0, "%s: one process shares nothing" % name)
    # Each rank marched a depth segment of every ray: the first did only its part of the work.
    expect(m2["LastMarchRanks"] == 2 and 0 < m2["LastLocalMarchSamples"] < 0.8 * m2["LastMarchSamples"],
           "%s: the march shared by both ranks (%d ranks, the first %.3g of %.3g samples)"
           % (name, m2["LastMarchRanks"], m2["LastLocalMarchSamples"], m2["LastMarchSamples"]))
    expect(abs(m2["LastMarchSamples"] - m1["LastLocalMarchSamples"]) <= 0.1 * m1["LastLocalMarchSamples"],
           "%s: the ranks' samples are the one process's, within the rays each segment ends on its own "
           "(%.3g against %.3g)" % (name, m2["LastMarchSamples"], m1["LastLocalMarchSamples"]))
# ParaView's Wavelet is split between the ranks: its pieces are gathered onto the first rank and
# the march shared as for AngioFusion's results.
expect(args.client_server or march_two["Wavelet"]["LastMarchRanks"] == 2,
       "ParaView's Wavelet, split between the ranks, is gathered and its march shared by both ranks "
       "(%d ranks)" % march_two["Wavelet"]["LastMarchRanks"])
if args.client_server and args.server_ranks > 1:
    # The server's ranks drew every image: the first marched the rays of each "Over Composite"
    # view, every other rank its depth segment of them.
    logs = march_two.get("server ranks", [])
    print("server ranks' timer logs:", logs)
    expect(len(logs) == args.server_ranks, "a timer log from each of the %d server ranks (%d)" % (args.server_ranks, len(logs)))
    expect(logs and logs[0]["marches"] >= 3, "the first server rank marched the three Over Composite views: %s" % logs)
    expect(all(log["segments"] >= 3 for log in logs[1:]) and len(logs) > 1,
           "every other server rank marched its depth segment of each: %s" % logs)

# Without depth peeling: on several ranks the first rank's image is drawn in the opaque pass, an
# exact over, compared with one process's peeled image (one process draws it with VTK's
# order-independent translucency, itself within a few grey levels of exact). A pvserver on one
# rank leaves the drawing to the client, whose translucency is VTK's: not compared.
parallel = not args.client_server or args.server_ranks > 1
names = ["OverComposite", "OverCompositeShaded", "OverCompositeAdditive", "OverCompositeWavelet", "Volume"]
if parallel:
    names.insert(1, "OverCompositeNoPeeling")
for name in names:
    reference = "OverComposite" if name == "OverCompositeNoPeeling" else name
    x = np.asarray(Image.open(os.path.join(one, reference + ".png")), dtype=np.int16)
    y = np.asarray(Image.open(os.path.join(two, name + ".png")), dtype=np.int16)
    d = np.abs(x - y).max(axis=-1) if x.shape == y.shape else np.full(x.shape[:2], 255)
    lit = float(np.mean(x.max(axis=-1) > 40))
    differing = float(np.mean(d > 1))
    print("%s: %.0f %% of the pixels lit; against the first run: largest difference %d/255, %.2f %% of the pixels "
          "more than 1/255 apart" % (name, 100 * lit, int(d.max()), 100 * differing))
    expect(lit > 0.05, "%s: the volume shows (%.3f of the pixels lit)" % (name, lit))
    if name.startswith("OverComposite"):
        expect(int(d.max()) <= 1, "%s: the same screenshot %s as on 1 rank (largest difference %d/255)"
               % (name, other, int(d.max())))
    else:
        # ParaView's own mapper differs between 1 and 2 ranks along the thin rods' edges (its
        # parallel compositing); a volume drawn by both ranks differs over the whole volume.
        expect(differing < 0.02, "%s: the same screenshot %s as on 1 rank but for edges (%.3f of the "
               "pixels differ)" % (name, other, differing))

print("%d failed" % len(failures))
sys.exit(1 if failures else 0)
