"""A CA and certificates for TLS tests, made with the `openssl` command (the README's way)."""

from __future__ import annotations

import pathlib
import subprocess


def openssl(*args: str, cwd: pathlib.Path) -> None:
    subprocess.run(["openssl", *args], cwd=cwd, check=True, capture_output=True)


def make_ca(d: pathlib.Path, name: str) -> None:
    """A self-signed CA: `name`.pem and `name`.key in `d`."""
    openssl(
        "req",
        "-x509",
        "-newkey",
        "rsa:2048",
        "-nodes",
        "-days",
        "2",
        "-subj",
        f"/CN={name}",
        "-keyout",
        f"{name}.key",
        "-out",
        f"{name}.pem",
        cwd=d,
    )


def make_cert(d: pathlib.Path, ca: str, name: str) -> None:
    """`name`.pem and `name`.key in `d`, signed by the CA `ca`, for 127.0.0.1 and localhost."""
    openssl(
        "req",
        "-newkey",
        "rsa:2048",
        "-nodes",
        "-subj",
        f"/CN={name}",
        "-keyout",
        f"{name}.key",
        "-out",
        f"{name}.csr",
        cwd=d,
    )
    (d / f"{name}.ext").write_text("subjectAltName=IP:127.0.0.1,DNS:localhost\n")
    openssl(
        "x509",
        "-req",
        "-in",
        f"{name}.csr",
        "-CA",
        f"{ca}.pem",
        "-CAkey",
        f"{ca}.key",
        "-CAcreateserial",
        "-days",
        "2",
        "-extfile",
        f"{name}.ext",
        "-out",
        f"{name}.pem",
        cwd=d,
    )


def make_cluster_certs(d: pathlib.Path) -> None:
    """ca, and scheduler, worker and client certificates signed by it (the README's names)."""
    d.mkdir(parents=True, exist_ok=True)
    make_ca(d, "ca")
    for name in ("scheduler", "worker", "client"):
        make_cert(d, "ca", name)


def tls_args(d: pathlib.Path, ca: str, name: str) -> list[str]:
    """The --tls-ca-file/--tls-cert/--tls-key options of `name` (dask and aerialfmu CLIs)."""
    return [
        "--tls-ca-file",
        str(d / f"{ca}.pem"),
        "--tls-cert",
        str(d / f"{name}.pem"),
        "--tls-key",
        str(d / f"{name}.key"),
    ]


def security(d: pathlib.Path, ca: str, name: str):
    """A distributed.Security of the client `name`, encryption required."""
    from distributed import Security

    return Security(
        tls_ca_file=str(d / f"{ca}.pem"),
        tls_client_cert=str(d / f"{name}.pem"),
        tls_client_key=str(d / f"{name}.key"),
        require_encryption=True,
    )
