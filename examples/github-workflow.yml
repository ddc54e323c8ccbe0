# GitHub Actions: run `gyroreq check` on every spec (and datasheet) under specs/ and
# annotate the offending lines.
# Copy to .github/workflows/gyroreq.yml in the repository that keeps the specs.
name: gyroreq check
on:
  pull_request:
    paths: ["specs/**.yaml", "specs/**.yml"]
  push:
    branches: [main]
jobs:
  check:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
        with:
          fetch-depth: 0  # the base branch, for gyroreq diff
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install gyroreq
        # edit the URL: the repository gyroreq is hosted in (add @<tag or SHA> to pin it)
        run: pip install "git+https://github.com/<owner>/gyroreq"
      - name: Check specs (annotations on the changed lines)
        run: gyroreq check 'specs/**/*.yaml' --format github
      - name: JUnit report
        if: always()
        run: gyroreq check 'specs/**/*.yaml' --format junit -o gyroreq-check.xml || true
      - name: What changed (pull requests; fails when a spec's verdict got worse)
        if: github.event_name == 'pull_request'
        run: |
          status=0
          for f in $(git diff --name-only "origin/${{ github.base_ref }}...HEAD" -- 'specs/*.yaml'); do
            [ -f "$f" ] || continue
            base="$RUNNER_TEMP/base-$(basename "$f")"
            git show "origin/${{ github.base_ref }}:$f" > "$base" 2>/dev/null || continue
            grep -q '^gyroreq:' "$f" || continue  # datasheets: gyroreq check validates them
            gyroreq diff "$base" "$f" || status=1
          done
          exit $status
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: gyroreq-check
          path: gyroreq-check.xml
