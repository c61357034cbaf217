"""The Dask side of `rotorbed fit --scheduler ADDR` (docs/fit.md): the fit's
evaluations on a Dask cluster, as examples/dask_sweep.py runs its cases.

rotorbed starts this helper with the folder of a bundle: its own binary
(`rotorbed`) and the fit's files (`obs.toml` with its records, `rotor.toml`,
`params.toml`). Every worker gets the bundle's bytes once (a worker plugin)
and writes them into a folder of its own, so workers on other machines need
no shared file system, only the same platform and Python packages. Then
each line on stdin is a batch of points ({"points": [[v, ...], ...]}, the
values as text); each point is a task that runs `rotorbed fit-residuals`
on a worker, and the answer is one line on stdout, {"residuals": [text,
...]} in the order of the points (each the residuals as rotorbed wrote
them: the numbers cross as text, every bit kept) or {"error": message}.
"""

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

PLUGIN = "rotorbed-fit"


def _bundle_plugin(files):
    from distributed.diagnostics.plugin import WorkerPlugin

    class Bundle(WorkerPlugin):
        """Writes the bundle into a temporary folder of the worker's;
        removes it when the worker closes."""

        idempotent = True

        def __init__(self, data):
            self.data = data
            self.folder = None

        def setup(self, worker):
            self.folder = tempfile.mkdtemp(prefix="rotorbed-fit-")
            for name, data in self.data.items():
                (pathlib.Path(self.folder) / name).write_bytes(data)
            os.chmod(pathlib.Path(self.folder) / "rotorbed", 0o755)

        def teardown(self, worker):
            if self.folder:
                shutil.rmtree(self.folder, ignore_errors=True)

    return Bundle(files)


def residuals(arguments, values):
    """A task: the residuals at `values` by this worker's rotorbed."""
    from distributed import get_worker

    folder = get_worker().plugins[PLUGIN].folder
    command = [os.path.join(folder, "rotorbed"), "fit-residuals", *arguments, "--values", ",".join(values)]
    done = subprocess.run(command, cwd=folder, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(done.stderr.strip() or f"rotorbed fit-residuals exited with {done.returncode}")
    return done.stdout.strip()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheduler", required=True, help="address of a Dask scheduler, or `local` for a LocalCluster")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster workers")
    ap.add_argument("--bundle", required=True, help="folder of the binary and the fit's files")
    ap.add_argument("--arguments", required=True, help="rotorbed fit-residuals' arguments, as a JSON list")
    a = ap.parse_args()
    from distributed import Client, LocalCluster

    files = {p.name: p.read_bytes() for p in pathlib.Path(a.bundle).iterdir() if p.is_file()}
    arguments = json.loads(a.arguments)
    if a.scheduler == "local":
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    else:
        cluster = None
        client = Client(a.scheduler)
    try:
        client.register_plugin(_bundle_plugin(files), name=PLUGIN)
        print(json.dumps({"ready": len(client.scheduler_info()["workers"])}), flush=True)
        for line in sys.stdin:
            points = json.loads(line)["points"]
            futures = client.map(residuals, [arguments] * len(points), points, pure=False)
            try:
                answer = {"residuals": client.gather(futures)}
            except Exception as e:  # a task's failure: its message, to rotorbed
                answer = {"error": str(e)}
            print(json.dumps(answer), flush=True)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    main()
