"""The two install lines of docs/install.md name exactly the packages the set-up
step (tools/setup.sh) installs, so that a user installing by hand gets what CI gets."""

import os
import re

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", ".."))
INSTALL = os.path.join(REPO, "docs", "install.md")


def setup_lists(text):
    lists = {}
    for name in ("DEBIAN_PKGS", "NOETIC_PKGS"):
        m = re.search(name + r"=\((.*?)\)", text, re.S)
        assert m, "tools/setup.sh has no %s list" % name
        lists[name] = m.group(1).split()
    return lists


def install_lines(text):
    blocks = re.findall(r"```bash\n(sudo apt-get install .*?)\n```", text, re.S)
    return [b.replace("\\\n", " ").split()[3:] for b in blocks]


def test_install_lines_match_the_setup_step():
    with open(os.path.join(REPO, "tools", "setup.sh")) as f:
        lists = setup_lists(f.read())
    with open(INSTALL) as f:
        lines = install_lines(f.read())
    assert len(lines) == 2, "docs/install.md needs the Debian 12 and the Noetic install line"
    assert lines[0] == lists["DEBIAN_PKGS"]
    assert lines[1] == lists["NOETIC_PKGS"]


def test_a_package_missing_from_the_install_lines_is_caught():
    with open(INSTALL) as f:
        text = f.read()
    lines = install_lines(text.replace(" libyaml-cpp-dev", "", 1))
    with open(os.path.join(REPO, "tools", "setup.sh")) as f:
        lists = setup_lists(f.read())
    assert lines[0] != lists["DEBIAN_PKGS"]
