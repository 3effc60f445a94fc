"""Triple counts of the real ontologies: what a standard RDF parser reads in each file against
what kbreg keeps of it.

For every RDF/XML and Turtle file under ``$KBREG_CORPORA/real_ontologies/`` (SOMA/DUL,
KnowRob and its robot models, Ontologenius' files), ``kbreg load-report`` loads the file alone
(with the local files its ``owl:imports`` name) and says which files it read, how many
statements it kept and left out, and how many triples SPARQL then sees, inferred ones
included; pyoxigraph parses the same files (leniently, relative IRIs against each file's
``file:`` IRI) and counts the triples it produces (as kbreg's report counts them, a triple
written twice twice) and the distinct ones (the graph's size). The script prints a table: file,
files read, pyoxigraph's triples and distinct triples, kbreg's kept, ignored and visible
triples, and the difference kept - pyoxigraph's triples. A file pyoxigraph cannot read (itself or one it imports) is reported and left out.

    python tests/python/real_ontologies.py --kbreg target/release/kbreg [--strict]

Exit status: 0 (after a ``skipped:`` line) without ``$KBREG_CORPORA``; with ``--strict``, 1
when any count differs or kbreg cannot load a file pyoxigraph reads, except the refusals of
``EXPECTED_REFUSALS`` (each must still be refused, with its reason); otherwise 0 (the table is
a measurement). ``.ci/run`` runs it with ``--strict`` (equal counts).
"""

import argparse
import json
import os
import pathlib
import subprocess
import sys

import pyoxigraph

# Files kbreg refuses on purpose, with what its error must say: a lenient parser reads part of
# them, kbreg loads a document whole or not at all.
EXPECTED_REFUSALS = {
    # the file stops in the middle of its last class (upstream, as shipped)
    "ontologenius/Compare/knowrob.owl": "is never closed (unexpected end of input)",
}

FORMATS = {
    ".owl": pyoxigraph.RdfFormat.RDF_XML,
    ".rdf": pyoxigraph.RdfFormat.RDF_XML,
    ".xml": pyoxigraph.RdfFormat.RDF_XML,
    ".ttl": pyoxigraph.RdfFormat.TURTLE,
    ".nt": pyoxigraph.RdfFormat.N_TRIPLES,
}


def ontology_files(root):
    """The RDF files under ``root`` (by extension), sorted."""
    return sorted(
        p for p in root.rglob("*") if p.is_file() and p.suffix.lower() in FORMATS
    )


def reference_triples(path):
    """The triples pyoxigraph reads in ``path``, in order and repeats included (blank nodes
    renamed apart from other files'), or the reason it cannot."""
    try:
        triples = list(
            pyoxigraph.parse(
                path=str(path),
                format=FORMATS.get(path.suffix.lower(), pyoxigraph.RdfFormat.RDF_XML),
                base_iri=path.resolve().as_uri(),
                lenient=True,
                rename_blank_nodes=True,
            )
        )
    except (SyntaxError, ValueError, OSError) as e:
        return None, str(e).splitlines()[0] if str(e) else type(e).__name__
    return triples, None


def kbreg_reports(kbreg, files):
    """``kbreg load-report`` on every file: its JSON line per file, by path."""
    run = subprocess.run(
        [kbreg, "load-report", *map(str, files)],
        capture_output=True,
        text=True,
        check=False,
    )
    reports = {}
    for line in run.stdout.splitlines():
        report = json.loads(line)
        reports[report["file"]] = report
    missing = [f for f in files if str(f) not in reports]
    if missing:
        sys.exit(
            f"kbreg load-report gave no line for {missing[0]}: {run.stderr.strip()}"
        )
    return reports


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kbreg", default=os.environ.get("KBREG_BIN", "kbreg"))
    parser.add_argument(
        "--strict", action="store_true", help="exit 1 when any count differs"
    )
    args = parser.parse_args()
    corpora = os.environ.get("KBREG_CORPORA")
    if not corpora:
        print(
            "skipped: needs the corpus collection's `real_ontologies`; set KBREG_CORPORA "
            "(.ci/run does)"
        )
        return 0
    root = pathlib.Path(corpora) / "real_ontologies"
    files = ontology_files(root)
    if not files:
        sys.exit(f"no RDF/XML or Turtle file under {root}")

    parsed = {}

    def triples_of(path):
        if path not in parsed:
            parsed[path] = reference_triples(path)
        return parsed[path]

    unreadable = [(f, triples_of(f)[1]) for f in files if triples_of(f)[0] is None]
    reports = kbreg_reports(
        args.kbreg, [f for f in files if triples_of(f)[0] is not None]
    )

    # the reference: the distinct triples of every file kbreg read for that file
    readable = []
    for f in files:
        if triples_of(f)[0] is None:
            continue
        read = [pathlib.Path(p) for p in reports[str(f)].get("files", [str(f)])]
        parsed_count, union, error = 0, set(), None
        for p in read:
            triples, error = triples_of(p)
            if triples is None:
                break
            parsed_count += len(triples)
            union.update(triples)
        if error is not None:
            unreadable.append(
                (f, f"imports {p.name}, which pyoxigraph cannot read: {error}")
            )
        else:
            readable.append((f, len(read), parsed_count, len(union)))
    header = (
        "file",
        "files",
        "pyoxigraph",
        "distinct",
        "kbreg kept",
        "ignored",
        "visible",
        "difference",
    )
    rows, differing, failed = [], 0, []
    for f, nfiles, count, distinct in readable:
        report = reports[str(f)]
        name = str(f.relative_to(root))
        if "error" in report:
            failed.append((name, report["error"]))
            rows.append(
                (name, str(nfiles), str(count), str(distinct), "error", "", "", "")
            )
            continue
        kept = report["statements"]
        ignored = sum(report["ignored"].values())
        difference = kept - count
        differing += difference != 0
        rows.append(
            (
                name,
                str(nfiles),
                str(count),
                str(distinct),
                str(kept),
                str(ignored),
                str(report["visible"]),
                f"{difference:+d}",
            )
        )
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    for r in [header, ["-" * w for w in widths], *rows]:
        cells = [
            c.ljust(w) if i == 0 else c.rjust(w)
            for i, (c, w) in enumerate(zip(r, widths))
        ]
        print("  ".join(cells))
    total_ref = sum(c for _, _, c, _ in readable)
    total_kept = sum(reports[str(f)].get("statements", 0) for f, _, _, _ in readable)
    print(
        f"{len(readable)} files: {total_ref} triples read by pyoxigraph, {total_kept} kept by "
        f"kbreg; {len(readable) - differing - len(failed)} equal, {differing} differ, "
        f"{len(failed)} not loaded by kbreg"
    )
    for name, error in failed:
        expected = name in EXPECTED_REFUSALS and EXPECTED_REFUSALS[name] in error
        print(f"not loaded by kbreg{' (expected)' if expected else ''}: {name}: {error}")
    for f, error in unreadable:
        print(f"left out (pyoxigraph cannot read it): {f.relative_to(root)}: {error}")
    unexpected = [
        name
        for name, error in failed
        if EXPECTED_REFUSALS.get(name) is None or EXPECTED_REFUSALS[name] not in error
    ]
    refused = {name for name, _ in failed}
    loaded_now = [
        name
        for name in EXPECTED_REFUSALS
        if name not in refused and any(str(f.relative_to(root)) == name for f, *_ in readable)
    ]
    for name in loaded_now:
        print(f"expected kbreg to refuse {name}, but it loaded: update EXPECTED_REFUSALS")
    if args.strict and (differing or unexpected or loaded_now):
        print(
            "--strict: kbreg does not keep every triple of these files", file=sys.stderr
        )
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
