#!/usr/bin/env python3
"""`rubsim study` on a dask.distributed cluster: each case of the study is one task, run by a worker
as `rubsim study ... --case K`; its folder comes back to this machine, and `rubsim study ... --gather`
writes the summary and the study map here, as a study run on one machine would have.

    .venv/bin/python scripts/study_dask.py --scheduler tcp://10.0.0.5:8786 -- \\
        --friction 0.1,0.2,0.3 --coating-modulus-pa 1e10,5e10 --out results/study

Everything after `--` is `rubsim study`'s own options (rotor file, --set, the sweep's options, --out),
given to every case as it is: a case's sweep is the same on a worker as here. --scheduler is any
address dask.distributed.Client accepts (a `dask scheduler`, or a LocalCluster's). The workers need
rubsim at the path --rubsim names (default: target/release/rubsim of this repository, resolved here)
and any rotor file at the same absolute path; each case runs in a temporary folder on its worker and
its files travel back through Dask. Prints which worker ran each case; --json writes that as well.
"""

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[1]


def option_value(options, name, default):
    """The value of `--name VALUE` or `--name=VALUE` among rubsim's options (the last one given)."""
    value = default
    for k, option in enumerate(options):
        if option == name and k + 1 < len(options):
            value = options[k + 1]
        elif option.startswith(name + "="):
            value = option[len(name) + 1 :]
    return value


def without_out(options):
    """rubsim's options without --out / -o (each case chooses its own)."""
    kept, skip = [], False
    for option in options:
        if skip:
            skip = False
        elif option in ("--out", "-o"):
            skip = True
        elif not option.startswith("--out="):
            kept.append(option)
    return kept


def absolute_config(options):
    """The options with a --config / -c path made absolute, so that a worker in another folder finds it."""
    resolved = list(options)
    for k, option in enumerate(resolved):
        if option in ("--config", "-c") and k + 1 < len(resolved):
            resolved[k + 1] = str(Path(resolved[k + 1]).resolve())
        elif option.startswith("--config="):
            resolved[k] = "--config=" + str(Path(option[len("--config=") :]).resolve())
    return resolved


def run_case(rubsim, options, index):
    """One task, on a worker: the study's case `index` in a temporary folder; returns its files."""
    try:
        from distributed import get_worker

        worker = get_worker().address
    except (ImportError, ValueError):
        worker = "local"
    with tempfile.TemporaryDirectory(prefix="rubsim-case-") as scratch:
        done = subprocess.run(
            [rubsim, "study", *options, "--case", str(index), "--out", scratch], capture_output=True, text=True
        )
        if done.returncode != 0:
            raise RuntimeError(f"case {index} on {worker}: rubsim failed:\n{done.stderr}")
        files = {
            str(path.relative_to(scratch)): path.read_bytes() for path in sorted(Path(scratch).rglob("*")) if path.is_file()
        }
    return {"index": index, "worker": worker, "files": files}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scheduler", required=True, help="the Dask scheduler's address, e.g. tcp://host:8786")
    parser.add_argument("--rubsim", type=Path, default=REPOSITORY / "target" / "release" / "rubsim")
    parser.add_argument("--json", type=Path, help="also write which worker ran each case here")
    parser.add_argument("options", nargs=argparse.REMAINDER, help="-- then rubsim study's options")
    args = parser.parse_args()
    options = args.options[1:] if args.options[:1] == ["--"] else args.options
    rubsim = str(args.rubsim.resolve())
    out = Path(option_value(options, "--out", option_value(options, "-o", "results"))).resolve()
    case_options = absolute_config(without_out(options))

    # The cases as rubsim numbers them; a bad option fails here, before the cluster is asked.
    listed = subprocess.run([rubsim, "study", *case_options, "--list-cases"], capture_output=True, text=True)
    if listed.returncode != 0:
        sys.exit(listed.stderr.strip())
    cases = [line.split(" ", 1) for line in listed.stdout.splitlines() if line.strip()]

    from dask.distributed import Client

    with Client(args.scheduler, timeout="30s") as client:
        futures = client.map(run_case, [rubsim] * len(cases), [case_options] * len(cases), [int(k) for k, _ in cases], pure=False)
        ran = []
        for future in futures:
            case = future.result()
            for name, data in case["files"].items():
                path = out / name
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_bytes(data)
            folder = cases[case["index"]][1]
            print(f"case {case['index']} ({folder}): {len(case['files'])} files from {case['worker']}")
            ran.append({"case": case["index"], "folder": folder, "worker": case["worker"]})

    gathered = subprocess.run([rubsim, "study", *case_options, "--gather", "--out", str(out)], capture_output=True, text=True)
    if gathered.returncode != 0:
        sys.exit(gathered.stderr.strip())
    print(gathered.stdout, end="")
    if args.json:
        args.json.write_text(json.dumps({"out": str(out), "cases": ran}, indent=1))


if __name__ == "__main__":
    main()
