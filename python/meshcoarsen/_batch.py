"""Many files at once: `meshcoarsen batch IN... -o OUTDIR -n N|P% [--jobs J]
[--timeout S] [coarsen options]` (the program runs `python3 -m meshcoarsen
batch`), or `meshcoarsen.batch(paths, outdir, n)`.

Each file is coarsened by the program in a process of its own (so that a
file past its time can be stopped, and a bad file harms no other), on J
processes at once (default: the machine's cores), or on a Dask distributed
cluster when a Client is given. The output goes to OUTDIR/<input file name>
(the input's format); OUTDIR/batch.jsonl gets one line per file: input,
output, the n and options asked, the report's figures, or the error. Files
whose output is already there, made with the same n and options, are
skipped (outputs are written whole or not at all), so a stopped batch goes
on where it was; an output that would replace its input is an error of
that file. The coarsening options are the library's table's (as the
program's): checked by the library's parser before any file is run, passed
to the program by name, none with a default of its own here."""

import json
import os
import shutil
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor, as_completed

from . import _options
from ._binding import ffi


def _program():
    program = os.environ.get("MESHCOARSEN_PROGRAM") or shutil.which("meshcoarsen")
    if not program:
        raise OSError("batch: the meshcoarsen program is not on PATH (scripts/setup.sh installs it)")
    return program


def _arguments(options):
    """The program's arguments for the options (by keyword, sorted; None:
    not given), each checked now by the library's parser: ValueError with
    its message for a name or a value it refuses."""
    scratch = ffi.new("mco_coarsen_options *")
    args = []
    for name, value in sorted(options.items()):
        if value is None:
            continue
        _options.set_option(scratch, name, value)
        entry = _options.KEYWORDS.get(str(name).lstrip("-").replace("-", "_"))
        if entry is None:  # n, which batch takes as an argument of its own
            raise ValueError("batch: %s is batch's argument n, not an option" % (name,))
        args += [entry["flag"], _options.text(value)]
    return args


class _ProgressError(Exception):
    """What a progress callable raised, carried out of the file's run (which
    it ends) to the caller of batch."""

    def __init__(self, error):
        super().__init__(str(error))
        self.error = error


def _run_with_progress(command, timeout, on_progress):
    """subprocess.run of the program with --progress-lines: each of its
    "progress DONE STAGE" lines on stderr goes to on_progress(done, stage)
    as it comes, the rest of stderr is kept. What on_progress raises ends
    the program and comes out as _ProgressError."""
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out, rest, fired = [], [], []

    def stop():
        if proc.poll() is None:  # still running: a timeout, not a run that just ended
            fired.append(True)
            proc.kill()

    reader = threading.Thread(target=lambda: out.append(proc.stdout.read()), daemon=True)
    reader.start()
    timer = threading.Timer(timeout, stop) if timeout else None
    if timer:
        timer.start()
    try:
        for text in proc.stderr:
            words = text.split()
            if len(words) == 3 and words[0] == "progress":
                try:
                    on_progress(float(words[1]), words[2])
                except BaseException as e:
                    raise _ProgressError(e) from e
            else:
                rest.append(text)
    except BaseException:
        proc.kill()
        raise
    finally:
        proc.wait()
        if timer:
            timer.cancel()
        reader.join()
    if fired:
        raise subprocess.TimeoutExpired(command, timeout)
    return subprocess.CompletedProcess(command, proc.returncode, "".join(out), "".join(rest))


def coarsen_file(path, outdir, n_text, args, timeout=None, program=None, on_progress=None):
    """One file: the program run on it, its report as a dict (the log's
    line). Never raises for a bad file. With `on_progress`, it is called
    with (done, stage) as the program's run goes on, done from 0 to 1."""
    program = program or _program()
    output = os.path.join(outdir, os.path.basename(path))
    line = {"input": path, "output": output, "n_asked": n_text, "arguments": list(args)}
    if os.path.abspath(output) == os.path.abspath(path) or (
            os.path.exists(output) and os.path.exists(path) and os.path.samefile(output, path)):
        line.update(status="error", error="%s: the output would replace the input (choose another OUTDIR)"
                    % path, seconds=0.0)
        return line
    start = time.monotonic()
    command = [program, "coarsen", path, output, "-n", n_text, "--json", "-q"] + list(args)
    try:
        if on_progress is None:
            done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
        else:
            done = _run_with_progress(command + ["--progress-lines"], timeout, on_progress)
    except subprocess.TimeoutExpired:
        line.update(status="timeout", error="stopped after %g s" % timeout, seconds=time.monotonic() - start)
        return line
    except OSError as e:
        line.update(status="error", error=str(e), seconds=time.monotonic() - start)
        return line
    seconds = time.monotonic() - start
    try:
        report = json.loads(done.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        report = None
    if done.returncode == 0 and report and "error" not in report:
        line.update(
            status="ok",
            seconds=seconds,
            n=report["n"],
            faces=report["output"]["faces"],
            input_faces=report["input"]["faces"],
            topology_changes=len(report["topology_changes"]["where"]),
            energy_final=report["energy_final"],
        )
    else:
        error = (report or {}).get("error", {})
        line.update(
            status="error",
            seconds=seconds,
            exit_code=done.returncode,
            error=error.get("message") or done.stderr.strip() or "exit code %d" % done.returncode,
        )
        if "n_min" in (report or {}):
            line.update(n_min=report["n_min"], n_max=report["n_max"])
    return line


def _but_threads(args):
    """The arguments but --threads (the output does not depend on it)."""
    if not isinstance(args, list):
        return None
    kept = []
    for i, a in enumerate(args):
        if a == "--threads" or (i > 0 and args[i - 1] == "--threads"):
            continue
        kept.append(a)
    return kept


def _done(outdir, n_text, args):
    """Outputs the log lists as made with this n and these options and that
    are still there."""
    done = {}
    log = os.path.join(outdir, "batch.jsonl")
    if os.path.exists(log):
        with open(log, encoding="utf-8") as f:
            for text in f:
                try:
                    line = json.loads(text)
                except ValueError:
                    continue  # a line cut short by a stop
                if (line.get("status") == "ok" and os.path.exists(line.get("output", ""))
                        and line.get("n_asked") == n_text
                        and _but_threads(line.get("arguments")) == _but_threads(args)):
                    done[line.get("input_path") or os.path.abspath(line["input"])] = line
    return done


def batch(paths, outdir, n, client=None, jobs=None, timeout=None, progress=None, file_progress=None,
          **options):
    """Coarsens every file of `paths` into `outdir`: one dict per file (the
    log's lines, in the order of `paths`), "status" "ok", "skipped" (done
    before), "error" or "timeout". Never raises for a bad file. With a Dask
    distributed `client`, the files run on its workers (each needs the
    program installed); else on `jobs` processes of this machine (default:
    its cores). `progress(done, total, line)` is called after each file;
    `file_progress(path, done, stage)` as each file's run goes on (the path
    as given, done from 0 to 1, only forward), from the threads that run
    the files (on this machine only: not with a Dask client); what it
    raises stops that file's run, no file starts after it, and it comes
    out of batch once the files running have ended."""
    n_text = _options.n_text(n)
    _options.set_option(ffi.new("mco_coarsen_options *"), "n", n_text)  # checked before any file
    args = _arguments(options)
    if timeout is not None and not timeout > 0:
        raise ValueError("timeout must be a positive number of seconds, not %r" % (timeout,))
    paths = [os.fspath(p) for p in paths]
    # the workers are given absolute paths (a Dask worker has a folder of
    # its own); the log keeps the paths as given
    absolute = [os.path.abspath(p) for p in paths]
    outdir = os.path.abspath(os.fspath(outdir))
    names = {}
    for p in paths:
        name = os.path.basename(p)
        if name in names and os.path.abspath(names[name]) != os.path.abspath(p):
            raise ValueError("batch: %s and %s would both be written to %s" % (names[name], p, name))
        names[name] = p
    os.makedirs(outdir, exist_ok=True)
    done_before = _done(outdir, n_text, args)
    results = [None] * len(paths)
    todo = []
    for i, p in enumerate(paths):
        if os.path.abspath(p) in done_before:
            results[i] = dict(done_before[os.path.abspath(p)], input=p, input_path=os.path.abspath(p),
                              status="skipped")
        else:
            todo.append(i)
    log_lock = threading.Lock()
    log = open(os.path.join(outdir, "batch.jsonl"), "a", encoding="utf-8")
    finished = [len(paths) - len(todo)]

    def record(i, line):
        line["input"], line["input_path"] = paths[i], absolute[i]
        results[i] = line
        with log_lock:
            log.write(json.dumps(line) + "\n")
            log.flush()
            finished[0] += 1
            if progress:
                progress(finished[0], len(paths), line)

    try:
        if client is not None:
            program = None  # each worker finds its own
            futures = {
                client.submit(coarsen_file, absolute[i], outdir, n_text, args, timeout, program, pure=False): i
                for i in todo
            }
            from distributed import as_completed as dask_completed

            for future in dask_completed(list(futures)):
                i = futures[future]
                try:
                    line = future.result()
                except Exception as e:  # a worker lost: the file is reported, not raised
                    line = {"input": paths[i], "output": os.path.join(outdir, os.path.basename(paths[i])),
                            "status": "error", "error": "worker: %s" % e}
                record(i, line)
        else:
            program = _program()
            workers = jobs or os.cpu_count() or 1
            with ThreadPoolExecutor(max_workers=workers) as pool:
                def watcher(i):
                    if file_progress is None:
                        return None
                    return lambda done, stage: file_progress(paths[i], done, stage)

                futures = {pool.submit(coarsen_file, absolute[i], outdir, n_text, args, timeout, program,
                                       watcher(i)): i
                           for i in todo}
                try:
                    for future in as_completed(futures):
                        record(futures[future], future.result())
                except _ProgressError as e:  # file_progress raised: no more files, and out it comes
                    pool.shutdown(wait=True, cancel_futures=True)
                    raise e.error
    finally:
        log.close()
    return results


class _Bar:
    """The terminal's line: the share of the whole batch done (the files
    finished and the shares of those running), the files finished of all,
    and the running files with their own shares; written again in place, at
    most ten times a second but at once when a file ends."""

    def __init__(self, total, stream=None):
        self.total, self.finished, self.running = total, 0, {}
        self.stream = stream or sys.stderr
        self.lock, self.last = threading.Lock(), 0.0

    def file(self, path, done, stage):
        with self.lock:
            self.running[path] = done
            self._show(False)

    def ended(self, done, total, line):
        with self.lock:
            self.running.pop(line.get("input"), None)
            self.finished = done
            self._show(True)

    def _show(self, now):
        if not now and time.monotonic() - self.last < 0.1:
            return
        self.last = time.monotonic()
        share = min(1.0, (self.finished + sum(self.running.values())) / max(self.total, 1))
        width = 24
        filled = int(width * share)
        files = " ".join("%s %d%%" % (os.path.basename(p), int(100 * d)) for p, d in list(self.running.items())[:3])
        self.stream.write("\rmeshcoarsen batch [%s%s] %3d%% %d/%d done  %-50.50s" % (
            "#" * filled, "." * (width - filled), int(100 * share), self.finished, self.total, files))
        self.stream.flush()


def _usage():
    """The usage line, with the coarsening options of the library's table."""
    lines, line = [], "usage: meshcoarsen batch IN... -o OUTDIR -n N|P% [--jobs J] [--timeout S]"
    for entry in _options.KEYWORDS.values():
        word = " [%s %s]" % (entry["flag"], entry["value_name"])
        if len(line) + len(word) > 100:
            lines.append(line)
            line = " " * 25
        line += word
    lines.append(line)
    return "\n".join(lines) + (
        "\neach IN coarsened to OUTDIR/<its name> (its format), one line per file in OUTDIR/batch.jsonl;"
        "\nfiles already done are skipped; exit code 0 only when every file succeeded"
        "\n(the options: meshcoarsen --help)")


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    inputs, outdir, n, jobs, timeout, options, quiet = [], None, None, None, None, {}, False
    flags = {entry["flag"]: keyword for keyword, entry in _options.KEYWORDS.items()}
    scratch = ffi.new("mco_coarsen_options *")
    i = 0
    try:
        while i < len(argv):
            a = argv[i]
            if a in ("-h", "--help"):
                print(_usage())
                return 0
            if a in ("-q", "--quiet"):
                quiet = True
            elif a in ("-o", "-n", "--jobs", "--timeout") or a in flags:
                if i + 1 >= len(argv):
                    raise ValueError("%s needs a value" % a)
                value = argv[i + 1]
                i += 1
                if a == "-o":
                    outdir = value
                elif a == "-n":
                    n = value
                elif a == "--jobs":
                    jobs = int(value)
                    if jobs < 1:
                        raise ValueError("--jobs takes a positive whole number")
                elif a == "--timeout":
                    timeout = float(value)
                    if not timeout > 0:
                        raise ValueError("--timeout takes a positive number of seconds")
                else:  # checked now, the message naming it as given here
                    _options.set_option(scratch, a, value)
                    options[flags[a]] = value
            elif a.startswith("-") and a != "-":
                raise ValueError("unknown option %r" % a)
            else:
                inputs.append(a)
            i += 1
        if not inputs or outdir is None or n is None:
            raise ValueError("needs input files, -o OUTDIR and -n N|P%")
    except ValueError as e:
        sys.stderr.write("meshcoarsen batch: %s\n%s\n" % (e, _usage()))
        return 2
    show = not quiet and sys.stderr.isatty()
    try:
        bar = _Bar(len(inputs)) if show else None
        lines = batch(inputs, outdir, n, jobs=jobs, timeout=timeout, progress=bar and bar.ended,
                      file_progress=bar and bar.file, **options)
    except (ValueError, OSError) as e:
        sys.stderr.write("meshcoarsen batch: %s\n" % e)
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("\nmeshcoarsen batch: interrupted (what was done is in the log)\n")
        return 130
    if show:
        sys.stderr.write("\n")
    failed = [line for line in lines if line["status"] not in ("ok", "skipped")]
    if not quiet:
        ok = sum(line["status"] == "ok" for line in lines)
        skipped = sum(line["status"] == "skipped" for line in lines)
        sys.stderr.write("meshcoarsen batch: %d coarsened, %d already done, %d failed (log: %s)\n" % (
            ok, skipped, len(failed), os.path.join(outdir, "batch.jsonl")))
        for line in failed:
            sys.stderr.write("  %s: %s: %s\n" % (line["input"], line["status"], line.get("error", "")))
    return 0 if not failed else 1


if __name__ == "__main__":
    sys.exit(main())
