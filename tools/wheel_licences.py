"""Adds the copyright and licence file of every library auditwheel grafted into a wheel.

auditwheel copies Debian's shared libraries (HDF5, libcurl, OpenSSL, GnuTLS, libgomp, ...) into
pygamer.libs/ but not their licences, which most of them require to travel with the binaries.
Its SBOM (<dist-info>/sboms/auditwheel.cdx.json) names the Debian package of each library; this
copies that package's /usr/share/doc/<package>/copyright into
<dist-info>/licenses/third-party/<package>.copyright, lists it in METADATA as a License-File,
and rewrites RECORD. Used by build_wheel.py after `auditwheel repair`.
"""
import base64
import hashlib
import json
import os
import re
import shutil
import tempfile
import zipfile

DEB = re.compile(r"^pkg:deb/debian/([a-z0-9][a-z0-9+.\-]*)@")
DOC = "/usr/share/doc"


class LicenceError(Exception):
    pass


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def debian_packages(sbom):
    """Sorted Debian package names of the SBOM's components."""
    found = {m.group(1) for c in json.loads(sbom).get("components", []) if (m := DEB.match(c.get("purl", "")))}
    return sorted(found)


def add_licences(wheel, doc=DOC):
    """Rewrites wheel in place with the copyright files of its grafted Debian packages; returns them."""
    with zipfile.ZipFile(wheel) as zf:
        names = zf.namelist()
        dist_info = next((n.split("/")[0] for n in names if re.match(r"[^/]+\.dist-info/METADATA$", n)), None)
        if dist_info is None:
            raise LicenceError(f"{wheel} has no .dist-info/METADATA")
        sbom_name = f"{dist_info}/sboms/auditwheel.cdx.json"
        if sbom_name not in names:
            raise LicenceError(f"{wheel} has no {sbom_name}: was it repaired by auditwheel 6.5 or later?")
        packages = debian_packages(zf.read(sbom_name))
        added = {}
        for package in packages:
            path = os.path.join(doc, package, "copyright")
            if not os.path.isfile(path):
                raise LicenceError(f"{path} does not exist: the licence of {package}, grafted into {wheel}, is unknown")
            with open(path, "rb") as f:
                added[f"{dist_info}/licenses/third-party/{package}.copyright"] = f.read()
        metadata = zf.read(f"{dist_info}/METADATA").decode()
        head, sep, body = metadata.partition("\n\n")
        head += "".join(f"\nLicense-File: third-party/{p}.copyright" for p in packages)
        rewritten = {f"{dist_info}/METADATA": (head + sep + body).encode(), **added}
        record_name = f"{dist_info}/RECORD"
        fd, tmp = tempfile.mkstemp(suffix=".whl", dir=os.path.dirname(os.path.abspath(wheel)))
        os.close(fd)
        try:
            record = []
            with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as out:
                for info in zf.infolist():
                    if info.filename == record_name:
                        continue
                    data = rewritten.pop(info.filename, None)
                    data = zf.read(info) if data is None else data
                    out.writestr(info, data)
                    if not info.is_dir():
                        record.append(_record_line(info.filename, data))
                for name, data in rewritten.items():
                    out.writestr(name, data)
                    record.append(_record_line(name, data))
                record.append(f"{record_name},,")
                out.writestr(record_name, "\n".join(record) + "\n")
            shutil.copymode(wheel, tmp)   # mkstemp's file is private (0600)
            shutil.move(tmp, wheel)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
    return packages
