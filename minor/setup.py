# Installs the Python package under src/minor (REP 8); called by catkin_python_setup().
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["minor", "minor.sim"], package_dir={"": "src"}))
