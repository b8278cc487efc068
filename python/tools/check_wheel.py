#!/usr/bin/env python3
"""Checks what a wheel of lpvbox holds (issue 22; run by scripts/check-wheel.sh, in CI):

    check_wheel.py WHEEL SOURCE_DIR

- the extension modules lpvbox/_lpvbox*.so and lpvbox/_highway*.so (issue 21);
- every file of SOURCE_DIR/python/lpvbox/ (bytecode caches aside), byte for byte, under lpvbox/,
  and nothing else there (no file left over from an earlier build);
- the command line as an executable data script, lpvbox-V.data/scripts/lpvbox (pip installs it
  into the environment's bin/);
- METADATA: Name lpvbox, Version = project(lpvbox VERSION ...) of CMakeLists.txt, Summary =
  its DESCRIPTION, License BSD-3-Clause, the license files LICENSE and THIRD-PARTY.md in
  the .dist-info, identical to the source tree's;
- nothing else at the top level (no headers, static libraries or CMake files of the C++ install).

Exit status 0 when all hold; 1 with one line per failed check otherwise; 2 on bad usage.
"""

import email.parser
import re
import stat
import sys
import zipfile
from pathlib import Path


def project_metadata(source_dir):
    text = (source_dir / "CMakeLists.txt").read_text(encoding="utf-8")
    call = re.search(r"^project\(\s*lpvbox\b(.*?)\)", text, re.MULTILINE | re.DOTALL).group(1)
    version = re.search(r"\bVERSION\s+([0-9.]+)", call).group(1)
    description = re.search(r'\bDESCRIPTION\s+"([^"]*)"', call).group(1)
    return version, description


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    wheel_path, source_dir = Path(argv[1]), Path(argv[2])
    version, description = project_metadata(source_dir)
    failures = []

    def check(condition, what):
        print(("ok   " if condition else "FAIL ") + what)
        if not condition:
            failures.append(what)

    check(re.fullmatch(rf"lpvbox-{re.escape(version)}-[^-]+-[^-]+-[^-]+\.whl", wheel_path.name)
          is not None, f"the wheel's name {wheel_path.name} carries version {version}")
    with zipfile.ZipFile(wheel_path) as wheel:
        infos = {info.filename: info for info in wheel.infolist()}
        names = set(infos)

        modules = []
        for module in ("_lpvbox", "_highway"):
            found = [n for n in names if re.fullmatch(rf"lpvbox/{module}[^/]*\.so", n)]
            check(len(found) == 1, f"one extension module lpvbox/{module}*.so (found {found})")
            modules += found

        package_dir = source_dir / "python" / "lpvbox"
        for path in sorted(package_dir.rglob("*")):
            relative = path.relative_to(package_dir).as_posix()
            if path.is_dir() or "__pycache__" in path.parts or path.suffix in (".pyc", ".pyo"):
                continue
            name = f"lpvbox/{relative}"
            check(name in names and wheel.read(name) == path.read_bytes(),
                  f"{name} is python/lpvbox/{relative}")

        expected = {f"lpvbox/{p.relative_to(package_dir).as_posix()}"
                    for p in package_dir.rglob("*") if p.is_file()
                    and "__pycache__" not in p.parts and p.suffix not in (".pyc", ".pyo")}
        extra = sorted(n for n in names if n.startswith("lpvbox/") and not n.endswith("/")
                       and n not in expected and n not in modules)
        check(not extra, f"nothing under lpvbox/ but the module and python/lpvbox/ (extra: {extra})")

        data = f"lpvbox-{version}.data"
        script = f"{data}/scripts/lpvbox"
        mode = infos[script].external_attr >> 16 if script in infos else 0
        check(script in names and mode & stat.S_IXUSR != 0,
              f"the command line {script}, executable (mode {oct(mode)})")
        check(script in names and wheel.read(script)[:4] == b"\x7fELF",
              f"{script} is the compiled lpvbox (ELF), not a wrapper")

        dist_info = f"lpvbox-{version}.dist-info"
        metadata_name = f"{dist_info}/METADATA"
        check(metadata_name in names, f"{metadata_name}")
        metadata = email.parser.Parser().parsestr(
            wheel.read(metadata_name).decode("utf-8") if metadata_name in names else "")
        check(metadata.get("Name") == "lpvbox", f"METADATA Name: lpvbox (got {metadata.get('Name')})")
        check(metadata.get("Version") == version,
              f"METADATA Version: {version} (got {metadata.get('Version')})")
        check(metadata.get("Summary") == description,
              f"METADATA Summary: {description!r} (got {metadata.get('Summary')!r})")
        check(metadata.get("License") == "BSD-3-Clause",
              f"METADATA License: BSD-3-Clause (got {metadata.get('License')})")
        license_files = metadata.get_all("License-File") or []
        for license_file in ("LICENSE", "THIRD-PARTY.md"):
            check(license_file in license_files, f"METADATA License-File: {license_file}")
            candidates = [f"{dist_info}/{license_file}", f"{dist_info}/licenses/{license_file}"]
            inside = [c for c in candidates if c in names]
            check(bool(inside) and wheel.read(inside[0]) == (source_dir / license_file).read_bytes(),
                  f"{dist_info}/{license_file} is the source tree's {license_file}")

        tops = sorted({n.split("/", 1)[0] for n in names})
        check(tops == sorted(["lpvbox", data, dist_info]),
              f"only lpvbox/, {data}/ and {dist_info}/ at the top (got {tops})")
        data_parts = sorted({n.split("/")[1] for n in names if n.startswith(data + "/")})
        check(data_parts == ["scripts"], f"only scripts/ in {data}/ (got {data_parts})")

    if failures:
        print(f"check_wheel.py: {len(failures)} check(s) failed for {wheel_path}", file=sys.stderr)
        return 1
    print(f"check_wheel.py: {wheel_path.name} holds what it should")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
