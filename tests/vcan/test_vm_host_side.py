"""Host-side pieces of the vcan VM that need no VM: kernel helpers, QEMU line, /proc parsing.

Each oracle is hand-made: a fake bzImage with a decoy xz header, modprobe and rcvlist_all text
as the real tools print it (the rcvlist sample was captured in the guest), cpuinfo lines.
"""

from __future__ import annotations

import lzma
from pathlib import Path

import pytest
from vcan_vm.job import GuestResult, Job, StepResult, Timeouts
from vcan_vm.kernel import ELF_MAGIC, XZ_MAGIC, KernelError, extract_vmlinux, parse_show_depends
from vcan_vm.procnet import interface_counter, parse_rcvlist
from vcan_vm.qemu import VmSpec, check_safe, choose_accel, has_hw_virtualisation, qemu_argv
from vcan_vm.vm import prepare_results_dir

# Captured from /proc/net/can/rcvlist_all in the guest with candump and the python-can receiver
# bound to vcan0 (Debian 6.1.0-58-amd64).
RCVLIST_SAMPLE = (
    "\nreceive list 'rx_all':\n  (any: no entry)\n"
    "  device   can_id   can_mask      function          userdata       matches  ident\n"
    "   vcan0     000    00000000  0000000088e048bf  0000000087deac4c         0  raw\n"
    "   vcan0     000    00000000  0000000088e048bf  00000000eb189694        50  raw\n\n"
)


def test_vmlinux_is_found_after_a_decoy_xz_header() -> None:
    elf = ELF_MAGIC + bytes(range(256)) * 4
    payload = lzma.compress(elf, format=lzma.FORMAT_XZ)
    blob = b"setup" + XZ_MAGIC + b"not an xz stream" + payload + b"\x00trailer"
    assert extract_vmlinux(blob) == elf


def test_bzimage_without_an_elf_payload_is_rejected() -> None:
    not_elf = lzma.compress(b"plain data", format=lzma.FORMAT_XZ)
    with pytest.raises(KernelError, match="no xz-compressed ELF payload"):
        extract_vmlinux(b"header" + not_elf)


def test_show_depends_gives_load_order_and_skips_builtins() -> None:
    text = (
        "insmod /k/lib/modules/6.1/kernel/net/can/can.ko \n"
        "builtin crc32c\n"
        "insmod /k/lib/modules/6.1/kernel/net/can/can-raw.ko \n"
    )
    assert parse_show_depends(text) == [
        Path("/k/lib/modules/6.1/kernel/net/can/can.ko"),
        Path("/k/lib/modules/6.1/kernel/net/can/can-raw.ko"),
    ]
    with pytest.raises(KernelError, match="unexpected modprobe"):
        parse_show_depends("modprobe: FATAL: Module vcan not found\n")


def test_rcvlist_entries_are_parsed_and_headers_skipped() -> None:
    entries = parse_rcvlist(RCVLIST_SAMPLE)
    assert [(e.device, e.can_id, e.can_mask, e.matches, e.ident) for e in entries] == [
        ("vcan0", "000", "00000000", 0, "raw"),
        ("vcan0", "000", "00000000", 50, "raw"),
    ]
    assert parse_rcvlist("\nreceive list 'rx_all':\n  (any: no entry)\n") == []


def test_interface_counter_reads_sysfs(tmp_path: Path) -> None:
    stats = tmp_path / "class" / "net" / "vcan0" / "statistics"
    stats.mkdir(parents=True)
    (stats / "tx_packets").write_text("50\n")
    assert interface_counter("vcan0", "tx_packets", sys_root=tmp_path) == 50


@pytest.mark.parametrize(
    ("flags", "expected"),
    [("fpu vme sse2 svm lahf_lm", True), ("fpu vmx sse2", True), ("fpu sse2 hypervisor", False)],
)
def test_hardware_virtualisation_is_read_from_cpu_flags(flags: str, expected: bool) -> None:
    assert has_hw_virtualisation(f"processor\t: 0\nflags\t\t: {flags}\n") is expected


def test_auto_accel_is_tcg_without_vmx_or_svm(tmp_path: Path) -> None:
    cpuinfo = tmp_path / "cpuinfo"
    cpuinfo.write_text("flags\t\t: fpu sse2 hypervisor\n")
    assert choose_accel("auto", cpuinfo) == "tcg"
    assert choose_accel("kvm", cpuinfo) == "kvm"
    with pytest.raises(ValueError, match="auto, kvm or tcg"):
        choose_accel("hvf", cpuinfo)


def test_qemu_line_uses_tcg_max_cpu_one_cpu_and_both_9p_shares(tmp_path: Path) -> None:
    spec = VmSpec(
        kernel=Path("/k/vmlinux"),
        initramfs=Path("/k/initramfs.cpio"),
        results_dir=Path("/r"),
        console_log=Path("/r/console.log"),
        params={"vcanvm_results": "/r"},
    )
    argv = qemu_argv(spec)
    joined = " ".join(argv)
    assert "-accel tcg -cpu max -smp 1 -m 1024" in joined
    assert argv[argv.index("-append") + 1].endswith(" vcanvm_results=/r")
    shares = [argv[i + 1] for i, a in enumerate(argv) if a == "-virtfs"]
    assert shares[0].startswith("local,path=/,mount_tag=hostroot,") and "readonly=on" in shares[0]
    assert shares[1].startswith("local,path=/r,mount_tag=results,")
    assert "readonly" not in shares[1]


@pytest.mark.parametrize("value", ["/a b", "/a,b", "/a=b", "/a'b"])
def test_unsafe_paths_are_refused_with_a_clear_message(value: str) -> None:
    with pytest.raises(ValueError, match="contains .*use a path without them"):
        check_safe("results folder", value)


def test_results_folder_under_a_guest_mount_is_refused() -> None:
    with pytest.raises(ValueError, match="under /run, which the guest mounts anew"):
        prepare_results_dir(Path("/run/vcan-results"))


def test_results_folder_not_made_by_vcan_vm_is_not_cleared(tmp_path: Path) -> None:
    folder = tmp_path / "results"
    folder.mkdir()
    (folder / "precious.txt").write_text("keep")
    with pytest.raises(ValueError, match="not made by vcan_vm"):
        prepare_results_dir(folder)
    assert (folder / "precious.txt").read_text() == "keep"
    (folder / "job.json").write_text("{}")  # now it looks like one of ours: it is emptied
    assert list(prepare_results_dir(folder).iterdir()) == []


def test_job_and_result_files_round_trip(tmp_path: Path) -> None:
    job = Job(
        results_dir=str(tmp_path),
        command=["ldw-demo", "--channel", "vcan0"],
        channel="vcan0",
        setup=[["ip", "link", "add", "dev", "vcan0", "type", "vcan"]],
        python="/venv/bin/python",
        receiver_script="/tools/vcan_vm/can_receiver.py",
        env={"PATH": "/venv/bin:/usr/bin"},
        timeouts=Timeouts(command_s=5.0),
    )
    assert Job.read(job.write(tmp_path)) == job
    result = GuestResult(
        kernel_release="6.1.0-58-amd64",
        setup=[StepResult(["ip", "link"], 0, "")],
        captured={"candump": 3},
        error=None,
    )
    result.write(tmp_path)
    assert GuestResult.read(tmp_path / "result.json") == result
