# Set-up and the two everyday commands. The virtual environment is made on first use.
#   make experiment   the main job: each example in separate processes (plant simulator,
#                     reference generator, adaptive controller, recorder), recorded to MCAP,
#                     with its figures; EXAMPLES="one_link" picks examples
#   make test         the test suite
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# Discovery stays on loopback: this machine must not send DDS traffic anywhere else.
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST
RUNS ?= runs
EXAMPLES ?= van_der_pol one_link flexible_joint flexible_joint_paper two_link two_link_mujoco ur5_1khz
# A domain of this run's own (1..100), so that two runs on one machine do not meet.
DOMAIN_ID ?= $(shell echo $$(( $$$$ % 100 + 1 )))

.PHONY: venv experiment test clean

venv: $(STAMP)

$(STAMP): requirements.txt setup.py setup.cfg package.xml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet -r requirements.txt
	$(BIN)/pip install --quiet --no-deps --no-build-isolation -e .
	@# setup.cfg puts the executables in lib/adaptive_ros (for ros2 run); link them onto PATH.
	cd $(BIN) && ln -sf ../lib/adaptive_ros/* .
	touch $(STAMP)

experiment: $(STAMP)
	@for ex in $(EXAMPLES); do \
	  $(BIN)/adaptive-ros-experiment config/$$ex.yaml --output $(RUNS)/$$ex \
	    --domain-id $(DOMAIN_ID) || exit 1; \
	done

# Foxglove's own packages, for the tests that decode recordings as Foxglove does.
FOXGLOVE := tests/foxglove/node_modules/.installed
$(FOXGLOVE): tests/foxglove/package.json tests/foxglove/package-lock.json
	cd tests/foxglove && npm ci --no-audit --no-fund --loglevel=error
	touch $(FOXGLOVE)

test: $(STAMP) $(FOXGLOVE)
	$(BIN)/python tests/run_suite.py

clean:
	rm -rf $(VENV) $(RUNS) build install log tests/foxglove/node_modules
