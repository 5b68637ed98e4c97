# The two quick-start commands, and the set-up step both run first.
.PHONY: demo test setup build clean

demo:  ## headless SLAM on the built-in simulated world: map + accuracy report
	@bash tools/demo.sh

test:  ## every test (gtest, pytest, rostest, lint); prints "N passed, N failed"
	@bash tools/test.sh

setup:  ## install missing system packages only
	@bash tools/setup.sh --no-build

build:  ## install what is missing, then build the catkin workspace in build/ws
	@bash tools/setup.sh

clean:
	rm -rf build output
