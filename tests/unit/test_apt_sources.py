"""scripts/apt-sources.sh: the host's apt mirrors and keyrings, read from its sources in
both formats, for setup-system.sh's deb-src entry and bare-debian-check.sh's root.
Exercised on sample sources files; the bare-Debian check itself is not run."""
import shutil
import subprocess

import pytest

from powderbench.paths import REPO

HELPER = REPO / "scripts" / "apt-sources.sh"
AWKS = [a for a in ("mawk", "gawk") if shutil.which(a)] or ["awk"]

DEBIAN_SOURCES = """\
Types: deb
# http://snapshot.debian.org/archive/debian/20250520T000000Z
URIs: http://mirror.example.org/debian
Suites: bookworm bookworm-updates
Components: main contrib
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: http://security.example.org/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb deb-src
URIs: http://old.example.org/debian
Suites: bookworm
Components: main
Enabled: no
"""

EMBEDDED_KEY = """\
Types: deb
URIs: https://vendor.example.com/apt
Suites: stable
Components: main
Signed-By:
 -----BEGIN PGP PUBLIC KEY BLOCK-----
 .
 mQINBF...
 -----END PGP PUBLIC KEY BLOCK-----
"""

ONE_LINE = """\
# the host's mirror, one-line format
deb [arch=amd64 signed-by=/etc/apt/keyrings/local.gpg] http://local.example.net/debian bookworm main non-free-firmware
deb http://local.example.net/debian bookworm-updates main  # trailing comment
# deb http://commented.example.net/debian bookworm main
deb-src http://local.example.net/debian bookworm main
"""


def sh(etc, script, awk="awk"):
    out = subprocess.run(["bash", "-c", f"set -euo pipefail; . {HELPER}; {script}"],
                         env={"PATH": "/usr/bin:/bin", "APT_ETC": str(etc), "AWK": awk},
                         capture_output=True, text=True, check=True)
    return out.stdout


@pytest.fixture
def deb822(tmp_path):
    tmp_path = tmp_path / "deb822"
    (tmp_path / "sources.list.d").mkdir(parents=True)
    (tmp_path / "sources.list").write_text("# see sources.list.d\n")
    (tmp_path / "sources.list.d" / "debian.sources").write_text(DEBIAN_SOURCES)
    (tmp_path / "sources.list.d" / "vendor.sources").write_text(EMBEDDED_KEY)
    # not a name apt reads: ignored
    (tmp_path / "sources.list.d" / "other.sources.disabled").write_text(
        "Types: deb\nURIs: http://disabled.example.org/debian\nSuites: bookworm\n")
    return tmp_path


@pytest.fixture
def one_line(tmp_path):
    tmp_path = tmp_path / "one_line"
    tmp_path.mkdir()
    (tmp_path / "sources.list").write_text(ONE_LINE)
    return tmp_path


@pytest.mark.parametrize("awk", AWKS)
def test_deb822_entries(deb822, awk):
    rows = [r.split("\t") for r in sh(deb822, "apt_entries", awk).splitlines()]
    key = "/usr/share/keyrings/debian-archive-keyring.gpg"
    assert rows == [
        ["deb", "http://mirror.example.org/debian", "bookworm", key, "main contrib"],
        ["deb", "http://mirror.example.org/debian", "bookworm-updates", key, "main contrib"],
        ["deb", "http://security.example.org/debian-security", "bookworm-security", key, "main"],
        ["deb", "https://vendor.example.com/apt", "stable", "-", "main"],   # an embedded key
    ]
    assert sh(deb822, "apt_uri bookworm", awk) == "http://mirror.example.org/debian\n"
    assert sh(deb822, "apt_keyring bookworm", awk) == key + "\n"
    assert sh(deb822, "apt_keyring stable", awk) == ""
    assert sh(deb822, "apt_uri bookworm deb-src", awk) == ""      # only in a disabled entry


@pytest.mark.parametrize("awk", AWKS)
def test_one_line_entries(one_line, awk):
    rows = [r.split("\t") for r in sh(one_line, "apt_entries", awk).splitlines()]
    assert rows == [
        ["deb", "http://local.example.net/debian", "bookworm", "/etc/apt/keyrings/local.gpg",
         "main non-free-firmware"],
        ["deb", "http://local.example.net/debian", "bookworm-updates", "-", "main"],
        ["deb-src", "http://local.example.net/debian", "bookworm", "-", "main"],
    ]
    assert sh(one_line, "apt_uri bookworm deb-src", awk) == "http://local.example.net/debian\n"


@pytest.mark.parametrize("awk", AWKS)
def test_the_roots_sources_are_the_hosts(deb822, one_line, awk):
    key = "/usr/share/keyrings/debian-archive-keyring.gpg"
    assert sh(deb822, "apt_root_sources bookworm", awk).splitlines() == [
        f"deb [signed-by={key}] http://mirror.example.org/debian bookworm main contrib",
        f"deb [signed-by={key}] http://mirror.example.org/debian bookworm-updates main contrib",
        f"deb [signed-by={key}] http://security.example.org/debian-security bookworm-security main",
    ]
    # DEBIAN_MIRROR replaces the main archive's URI, not the security archive's
    assert sh(deb822, "apt_root_sources bookworm http://override.example/debian", awk).splitlines()[1:] == [
        f"deb [signed-by={key}] http://override.example/debian bookworm-updates main contrib",
        f"deb [signed-by={key}] http://security.example.org/debian-security bookworm-security main",
    ]
    # a host without a security entry: the root has none either (no fixed host is written)
    assert sh(one_line, "apt_root_sources bookworm", awk).splitlines() == [
        "deb [signed-by=/etc/apt/keyrings/local.gpg] http://local.example.net/debian bookworm "
        "main non-free-firmware",
        "deb http://local.example.net/debian bookworm-updates main",
    ]


@pytest.mark.parametrize("awk", AWKS)
def test_the_deb_src_entry_takes_the_binary_entrys_uri_and_keyring(deb822, one_line, awk):
    assert sh(deb822, "apt_src_entry bookworm main", awk) == (
        "Types: deb-src\nURIs: http://mirror.example.org/debian\nSuites: bookworm\n"
        "Components: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n")
    assert sh(one_line, "apt_src_entry bookworm", awk) == (
        "Types: deb-src\nURIs: http://local.example.net/debian\nSuites: bookworm\n"
        "Components: main non-free-firmware\nSigned-By: /etc/apt/keyrings/local.gpg\n")


def test_no_entry_for_the_suite_fails(tmp_path):
    (tmp_path / "sources.list").write_text("deb http://x.example/debian trixie main\n")
    assert sh(tmp_path, "apt_uri bookworm") == ""
    with pytest.raises(subprocess.CalledProcessError):
        sh(tmp_path, "apt_src_entry bookworm")


def test_the_scripts_take_their_mirrors_from_the_helper():
    bare = (REPO / "scripts" / "bare-debian-check.sh").read_text()
    setup = (REPO / "scripts" / "setup-system.sh").read_text()
    for text in (bare, setup):
        assert "apt-sources.sh" in text and "deb.debian.org" not in text
    assert "apt_root_sources" in bare and "apt_src_entry" in setup
