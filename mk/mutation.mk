# Mutation testing (docs/TESTING.md): tools/mutation/mutants.py lists the mutants of
# libroneld and of the Python rules that decide outcomes; tools/mutation/run.py applies
# each, rebuilds only what it touches, runs its test group and prints
# `mutation score: K/N` with the survivors.
#   make mutation      - every mutant (about 30 min on 2 loaded cores; not part of make test)
#   make mutation-ci   - the bounded subset (ci=True), run by `make test`
.PHONY: mutation mutation-ci

mutation: venv
	$(VPY) tools/mutation/run.py

# Needs the venv's cython (or the package build's C files, pyroneld/_*.c), which `make test`
# has just made via `venv`.
mutation-ci: $(VPY)
	$(VPY) tools/mutation/run.py --ci
