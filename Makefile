.PHONY: install test lint bench
install:
	pip install -e '.[test]'
test:
	python -m pytest -q
lint:
	ruff check vtb_cli tests benchmarks
bench:
	python benchmarks/run_all.py
