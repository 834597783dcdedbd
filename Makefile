# pandapen: `make demo` sets up .venv and runs the seed's job; `make test` checks everything.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
OUT := out
TILTED_BOARD := --board-origin 0.5,0.1,0.45 --board-normal -1,0,1 --board-up 1,0,1

.PHONY: demo test lint typecheck pytest docs bench docs-figures clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev,viz,draw,timing,sim,robot,place,plan,docs,studio,table]"
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/pandapen trace --radius 0.1 --period 5 --out $(OUT)
	$(BIN)/pandapen torques --force -5,0,0 --out $(OUT)

test: lint typecheck docs pytest

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

typecheck: $(STAMP)
	$(BIN)/mypy

pytest: $(STAMP)
	$(BIN)/pytest

# The documentation site, built strictly (a broken link or reference fails it) into out/site.
docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --quiet

bench: $(STAMP)
	$(BIN)/python benchmarks/bench.py
	$(BIN)/python benchmarks/drawing_speed.py
	$(BIN)/python benchmarks/planning_cpu.py
	$(BIN)/python benchmarks/placement.py
	$(BIN)/python benchmarks/preview.py

docs-figures: $(STAMP)
	$(BIN)/pandapen trace --out docs/figures
	$(BIN)/pandapen torques --out docs/figures
	$(BIN)/pandapen compare --out docs/figures
	$(BIN)/pandapen trace --start auto --timing smooth --no-plot --out $(OUT) \
		--snapshot docs/figures/snapshot.png --animate $(OUT)/animation.html
	rm -rf $(OUT)/chromium-profile
	chromium --headless --no-sandbox --disable-gpu --disable-background-networking \
		--disable-component-update --no-first-run --user-data-dir=$(OUT)/chromium-profile \
		--enable-unsafe-swiftshader --use-angle=swiftshader --window-size=900,600 \
		--virtual-time-budget=3000 --screenshot=docs/figures/animation.png \
		file://$(CURDIR)/$(OUT)/animation.html
	$(BIN)/pandapen draw --text pandapen --height 0.04 $(TILTED_BOARD) --out $(OUT) \
		--snapshot docs/figures/drawing-snapshot.png
	cp $(OUT)/drawing.png docs/figures/drawing.png
	$(BIN)/pandapen place examples/svg/logo.svg --width 0.12 --out $(OUT)
	cp $(OUT)/place.png docs/figures/place.png
	$(BIN)/python docs/studio_screenshots.py
	rm -f docs/figures/*.csv

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache .mypy_cache .ruff_cache
