"""The EXAMPLES epilog of each subcommand's ``--help``: command lines a user can paste.

Paths are those of the repository's bundled specs and datasheets (``gyroreq example NAME -o
FILE`` writes any of them where you are). tests/test_cli_conventions.py parses every line
with the real parser, so an example cannot name an option that does not exist.
"""

from __future__ import annotations

EXAMPLES: dict[str, tuple[tuple[str, str], ...]] = {
    "report": (
        ("gyroreq report specs/cyclone4.yaml", "the paper's budget (Markdown, Table 1 layout)"),
        ("gyroreq report specs/balanced.yaml -o report.html", "HTML with plots and a what-if panel"),
        ("gyroreq report specs/balanced.yaml --solve-for alignment.time",
         "also the shortest alignment time that meets the requirement"),
        ("gyroreq report specs/compare-45N.yaml --sensors catalogue:honeywell-hg9900",
         "one datasheet's report against the spec's requirement"),
        ("gyroreq report specs/cyclone4.yaml --set site.latitude='60 deg' --format json",
         "a what-if, as JSON"),
        ("gyroreq example cyclone4 | gyroreq report -", "the spec from standard input"),
    ),
    "check": (
        ("gyroreq check 'specs/*.yaml'", "every bundled spec; exit 1 when a check fails"),
        ("gyroreq check specs/balanced.yaml --format json -o check.json --junit check.xml",
         "JSON for people and JUnit for CI in one run"),
        ("gyroreq check specs/balanced.yaml --format github", "GitHub Actions annotations"),
    ),
    "compare": (
        ("gyroreq compare specs/compare-45N.yaml", "the spec's candidates: list, ranked"),
        ("gyroreq compare specs/compare-45N.yaml specs/datasheets/honeywell-hg9900.yaml "
         "specs/datasheets/sensonor-stim300.yaml -o compare.html", "two datasheets, as HTML"),
        ("gyroreq compare specs/north-finder.yaml --procedures 1,2,4", "alignment procedures side by side"),
    ),
    "schema": (
        ("gyroreq schema", "the JSON Schema of spec files"),
        ("gyroreq schema --datasheet -o datasheet.schema.json", "the datasheet schema, to a file"),
        ("gyroreq schema report", "the JSON Schema of `gyroreq report --format json`"),
    ),
    "simulate": (
        ("gyroreq simulate specs/cyclone4.yaml --runs 2000", "Monte Carlo against the analytic budget"),
        ("gyroreq simulate specs/cyclone4.yaml --per-term --runs 500 -o sim.html",
         "each term simulated alone too"),
        ("gyroreq simulate specs/cyclone4.yaml --format json --reproducible",
         "byte-identical JSON for the same seed"),
    ),
    "sweep": (
        ("gyroreq sweep specs/cyclone4.yaml --over site.latitude --from '0 deg' --to '80 deg'",
         "ΔA against latitude"),
        ("gyroreq sweep specs/cyclone4.yaml --over alignment.time --from '60 s' --to '3600 s' --log "
         "-o sweep.html", "against alignment time, log-spaced, as HTML"),
    ),
    "example": (
        ("gyroreq example", "list the bundled specs and datasheets"),
        ("gyroreq example cyclone4 -o cyclone4.yaml", "write one to a file to edit"),
    ),
    "import": (
        ("gyroreq import kalibr imu.yaml -o my-imu.yaml --technology MEMS",
         "a Kalibr IMU configuration as a datasheet"),
    ),
    "export": (
        ("gyroreq export kalibr specs/balanced.yaml --tolerances --rate 200 "
         "--accel-random-walk '4.33e-4 m/s^3/sqrt(Hz)' -o imu.yaml",
         "balanced tolerances as a Kalibr imu.yaml"),
        ("gyroreq export matlab specs/balanced.yaml --rate 200", "an imuSensor snippet"),
    ),
    "allan": (
        ("gyroreq allan gyro.csv --rate 100 --unit deg/s -o gyro.yaml --html gyro.html",
         "Allan deviation of a log of rates in deg/s, fitted noise terms as a datasheet"),
        ("gyroreq allan imu.csv --rate 200 -o imu.yaml",
         "a CSV whose header states the unit (gyro_x [rad/s], gyro_y [rad/s], gyro_z [rad/s])"),
        ("gyroreq allan gyro.npy --rate 400 --kind increment --unit rad --mask specs/balanced.yaml",
         "angle increments in rad against the spec's balanced tolerances (exit 1 when not met)"),
    ),
    "completion": (
        ("gyroreq completion bash > ~/.local/share/bash-completion/completions/gyroreq",
         "bash completion for every subcommand and option"),
        ("gyroreq completion zsh > \"${fpath[1]}/_gyroreq\"", "the same for zsh"),
    ),
    "diff": (
        ("gyroreq diff old.yaml new.yaml", "what changed between two specs"),
        ("gyroreq diff old-report.json new-report.json --format json", "between two JSON reports"),
    ),
}
"""Per subcommand: (command line, what it does)."""


def epilog(command: str) -> str | None:
    """The ``EXAMPLES`` block of ``command``'s help (None when it has none)."""
    lines = EXAMPLES.get(command)
    if not lines:
        return None
    body = "\n".join(f"  {line}\n      {what}" for line, what in lines)
    return f"examples:\n{body}"
