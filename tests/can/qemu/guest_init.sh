#!/bin/busybox sh
# /init of the real-kernel CAN test's initramfs (built by run_vcan_guest.sh): loads the CAN
# modules extracted from Debian's kernel package, creates vcan0, records the bus with
# candump while vcan_guest runs the CANopen master against the simulated drive, then the
# link-down and receive-overflow checks (after candump, which they would disturb). Console (ttyS0): "CONCERTO_RESULT <step> <exit status>" lines and the
# guest's own output; the second serial port (ttyS1): the candump trace. Powers off at the
# end, so QEMU (-no-reboot) exits; a panic exits it too (panic=-1).
export PATH=/bin:/sbin:/usr/bin:/usr/sbin
/bin/busybox mkdir -p /proc /sys /dev /tmp /sbin /usr/sbin /usr/bin
/bin/busybox --install -s
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev

# Insertion order of CANOPEN.md: vcan links against can-dev; can-raw against can.
for m in can-dev vcan can can-raw; do
  insmod /modules/$m.ko
  echo "CONCERTO_RESULT insmod-$m $?"
done
ip link add dev vcan0 type vcan && ip link set vcan0 up
echo "CONCERTO_RESULT vcan0 $?"

# candump: log format, kernel drop counter (-d prints DROPCOUNT lines), an 8 MiB receive
# buffer (root may force it) so a TCG-slow candump loses nothing of a fast virtual-time run,
# and exit after 2 s without a frame: it reads its queue to the end first, which a kill at
# an arbitrary moment would not wait for.
candump -L -d -r 8388608 -T 2000 vcan0 > /tmp/trace.log 2> /tmp/candump.err &
candump_pid=$!
# Start the traffic only once candump's socket is registered on vcan0, else the first frames
# would be missing from the trace. /proc/net/can/rcvlist_all names the device either way:
# "(vcan0: no entry)" until a receiver is bound, an entry line after.
ready=0
for i in $(seq 1 100); do
  if grep vcan0 /proc/net/can/rcvlist_all 2> /dev/null | grep -qv "no entry"; then ready=1; break; fi
  sleep 0.1
done
echo "CONCERTO_RESULT candump-ready $ready"

/bin/vcan_guest canopen
echo "CONCERTO_RESULT canopen $?"
wait $candump_pid
echo "CONCERTO_RESULT candump $?"
cat /tmp/candump.err
echo "CONCERTO_TRACE_BEGIN" > /dev/ttyS1
cat /tmp/trace.log > /dev/ttyS1
echo "CONCERTO_TRACE_END" > /dev/ttyS1
echo "CONCERTO_RESULT trace-lines $(wc -l < /tmp/trace.log)"

/bin/vcan_guest linkdown
echo "CONCERTO_RESULT linkdown $?"
/bin/vcan_guest overflow
echo "CONCERTO_RESULT overflow $?"
echo "CONCERTO_DONE"
poweroff -f
