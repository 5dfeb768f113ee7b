.PHONY: install test lint bench
install:
	pip install -e '.[test]'
test:
	python -m pytest -q
lint:
	ruff check vtb_cli tests benchmarks
	mypy vtb_cli
bench:
	python benchmarks/run_all.py
