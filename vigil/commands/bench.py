"""The `vigil bench` command group: one sub-command per benchmark."""

from __future__ import annotations


def bench_subparsers(subparsers):
    """The sub-parsers of `vigil bench`, made by whichever benchmark registers first."""
    if "bench" not in subparsers.choices:
        parser = subparsers.add_parser("bench", help="run a benchmark (prints a table, writes JSON)",
                                       description=__doc__)
        parser.set_defaults(bench_group=parser.add_subparsers(dest="benchmark", metavar="BENCHMARK",
                                                              required=True))
    return subparsers.choices["bench"].get_default("bench_group")
