// SPDX-License-Identifier: GPL-2.0
/*
 * qshade_vspi - a virtual SPI controller for qshade's real-kernel tests.
 *
 * Registers one SPI controller (bus number `bus`, default 0) with one device on chip select
 * `cs` (default 0) whose modalias is "dh2228fv", so the built-in spidev driver binds to it
 * and /dev/spidev<bus>.<cs> appears. Every transfer is looped back (rx = tx, or zeros for a
 * read-only transfer) and recorded: the bytes sent (MOSI), and per transfer its length,
 * speed, bits per word, mode and the level of up to four "watched" GPIO lines sampled when
 * the transfer starts (e.g. a panel's DC and RESET lines on a gpio-sim chip), so a test can
 * reconstruct the (DC level, byte) stream exactly as it crossed the kernel.
 *
 * debugfs, under /sys/kernel/debug/qshade_vspi/:
 *   data    (r)  the recorded MOSI bytes, concatenated (at most `capacity` bytes)
 *   xfers   (r)  one line per transfer: "off len speed_hz bits mode levels t_ns": off = its
 *                first byte in data, levels = one character per watched line ('0', '1', '?'
 *                if unreadable) or '-', t_ns = CLOCK_MONOTONIC (ktime_get_ns) at its start
 *   stats   (r)  "messages N", "transfers N", "bytes N", "dropped_bytes N",
 *                "dropped_xfers N", "max_len N", "cs_changes N"
 *   watch   (rw) write "label:offset[,label:offset...]" (gpiochip label, line offset; up
 *                to 4) to sample those lines per transfer; write an empty line to clear
 *   clear   (w)  write anything: forget everything recorded (counters too)
 *
 * Written for qshade (GPL-2.0, like any kernel module); built out of tree.
 */
#include <linux/atomic.h>
#include <linux/debugfs.h>
#include <linux/fs.h>
#include <linux/gpio/consumer.h>
#include <linux/gpio/driver.h>
#include <linux/kernel.h>
#include <linux/ktime.h>
#include <linux/module.h>
#include <linux/mutex.h>
#include <linux/platform_device.h>
#include <linux/seq_file.h>
#include <linux/slab.h>
#include <linux/spi/spi.h>
#include <linux/string.h>
#include <linux/uaccess.h>
#include <linux/vmalloc.h>

#define DRV_NAME "qshade_vspi"
#define VSPI_MAX_WATCH 4

static int bus;
module_param(bus, int, 0444);
MODULE_PARM_DESC(bus, "SPI bus number (default 0: /dev/spidev0.<cs>)");
static int cs;
module_param(cs, int, 0444);
MODULE_PARM_DESC(cs, "chip select of the spidev device (default 0)");
static unsigned int capacity = 4 << 20;
module_param(capacity, uint, 0444);
MODULE_PARM_DESC(capacity, "bytes of MOSI data kept (default 4 MiB)");
static unsigned int max_xfers = 65536;
module_param(max_xfers, uint, 0444);
MODULE_PARM_DESC(max_xfers, "transfer records kept (default 65536)");
static unsigned int max_hz = 125000000;
module_param(max_hz, uint, 0444);
MODULE_PARM_DESC(max_hz, "controller max_speed_hz (default 125 MHz)");

struct vspi_xfer {
	u64 t_ns;
	u32 off;
	u32 len;
	u32 speed_hz;
	u8 bits;
	u8 mode;
	char levels[VSPI_MAX_WATCH + 1];
};

struct vspi {
	struct mutex lock;		/* protects everything below */
	u8 *data;			/* capacity bytes */
	size_t used;
	struct vspi_xfer *xf;		/* max_xfers records */
	size_t nxf;
	u64 messages, transfers, bytes, dropped_bytes, dropped_xfers, max_len;
	atomic64_t cs_changes;
	struct gpio_desc *watch[VSPI_MAX_WATCH];
	char watch_spec[VSPI_MAX_WATCH][48];
	int nwatch;
};

static struct vspi vs;
static struct platform_device *vspi_pdev;
static struct spi_device *vspi_dev;
static struct dentry *vspi_dir;

static void vspi_clear_locked(void)
{
	vs.used = 0;
	vs.nxf = 0;
	vs.messages = vs.transfers = vs.bytes = 0;
	vs.dropped_bytes = vs.dropped_xfers = vs.max_len = 0;
	atomic64_set(&vs.cs_changes, 0);
}

/* ---- the controller ------------------------------------------------------------------- */

static int vspi_prepare_message(struct spi_controller *ctlr, struct spi_message *msg)
{
	mutex_lock(&vs.lock);
	vs.messages++;
	mutex_unlock(&vs.lock);
	return 0;
}

static void vspi_set_cs(struct spi_device *spi, bool enable)
{
	atomic64_inc(&vs.cs_changes); /* may be called where sleeping is not allowed */
}

static int vspi_transfer_one(struct spi_controller *ctlr, struct spi_device *spi,
			     struct spi_transfer *t)
{
	char levels[VSPI_MAX_WATCH + 1];
	u64 t_ns = ktime_get_ns();
	int i;

	mutex_lock(&vs.lock);
	/* Sample the watched lines first: their level is the one while these bytes cross. */
	for (i = 0; i < vs.nwatch; i++) {
		int v = gpiod_get_raw_value_cansleep(vs.watch[i]);

		levels[i] = v < 0 ? '?' : (v ? '1' : '0');
	}
	if (vs.nwatch == 0)
		levels[i++] = '-';
	levels[i] = '\0';

	vs.transfers++;
	vs.bytes += t->len;
	if (t->len > vs.max_len)
		vs.max_len = t->len;
	if (vs.nxf < max_xfers) {
		struct vspi_xfer *x = &vs.xf[vs.nxf++];

		x->t_ns = t_ns;
		x->off = (u32)vs.used;
		x->len = t->len;
		x->speed_hz = t->speed_hz;
		x->bits = t->bits_per_word;
		x->mode = (u8)(spi->mode & (SPI_CPHA | SPI_CPOL));
		memcpy(x->levels, levels, sizeof(levels));
	} else {
		vs.dropped_xfers++;
	}
	if (t->tx_buf) {
		size_t room = capacity - vs.used;
		size_t n = min_t(size_t, room, t->len);

		memcpy(vs.data + vs.used, t->tx_buf, n);
		vs.used += n;
		vs.dropped_bytes += t->len - n;
	}
	mutex_unlock(&vs.lock);

	/* Loopback: MISO = MOSI. */
	if (t->rx_buf) {
		if (t->tx_buf)
			memcpy(t->rx_buf, t->tx_buf, t->len);
		else
			memset(t->rx_buf, 0, t->len);
	}
	return 0; /* done synchronously */
}

/* ---- debugfs ---------------------------------------------------------------------------- */

static ssize_t data_read(struct file *f, char __user *buf, size_t len, loff_t *ppos)
{
	ssize_t r;

	mutex_lock(&vs.lock);
	r = simple_read_from_buffer(buf, len, ppos, vs.data, vs.used);
	mutex_unlock(&vs.lock);
	return r;
}

static const struct file_operations data_fops = {
	.owner = THIS_MODULE,
	.open = simple_open,
	.read = data_read,
	.llseek = default_llseek,
};

static void *xfers_start(struct seq_file *m, loff_t *pos)
{
	mutex_lock(&vs.lock);
	return *pos < (loff_t)vs.nxf ? &vs.xf[*pos] : NULL;
}

static void *xfers_next(struct seq_file *m, void *v, loff_t *pos)
{
	++*pos;
	return *pos < (loff_t)vs.nxf ? &vs.xf[*pos] : NULL;
}

static void xfers_stop(struct seq_file *m, void *v)
{
	mutex_unlock(&vs.lock);
}

static int xfers_show(struct seq_file *m, void *v)
{
	const struct vspi_xfer *x = v;

	seq_printf(m, "%u %u %u %u %u %s %llu\n", x->off, x->len, x->speed_hz, x->bits, x->mode,
		   x->levels, x->t_ns);
	return 0;
}

static const struct seq_operations xfers_sops = {
	.start = xfers_start,
	.next = xfers_next,
	.stop = xfers_stop,
	.show = xfers_show,
};

static int xfers_open(struct inode *inode, struct file *f)
{
	return seq_open(f, &xfers_sops);
}

static const struct file_operations xfers_fops = {
	.owner = THIS_MODULE,
	.open = xfers_open,
	.read = seq_read,
	.llseek = seq_lseek,
	.release = seq_release,
};

static int stats_show(struct seq_file *m, void *v)
{
	mutex_lock(&vs.lock);
	seq_printf(m, "messages %llu\ntransfers %llu\nbytes %llu\ndropped_bytes %llu\n"
		   "dropped_xfers %llu\nmax_len %llu\ncs_changes %llu\n",
		   vs.messages, vs.transfers, vs.bytes, vs.dropped_bytes, vs.dropped_xfers,
		   vs.max_len, (u64)atomic64_read(&vs.cs_changes));
	mutex_unlock(&vs.lock);
	return 0;
}
DEFINE_SHOW_ATTRIBUTE(stats);

static ssize_t clear_write(struct file *f, const char __user *buf, size_t len, loff_t *ppos)
{
	mutex_lock(&vs.lock);
	vspi_clear_locked();
	mutex_unlock(&vs.lock);
	return len;
}

static const struct file_operations clear_fops = {
	.owner = THIS_MODULE,
	.open = simple_open,
	.write = clear_write,
	.llseek = noop_llseek,
};

static int match_label(struct gpio_chip *gc, void *data)
{
	return gc->label && strcmp(gc->label, data) == 0;
}

/* "label:offset" -> descriptor (not requested: we only read the level the owner drives). */
static struct gpio_desc *watch_lookup(char *spec)
{
	char *colon = strrchr(spec, ':');
	struct gpio_chip *gc;
	unsigned int off;

	if (!colon || kstrtouint(colon + 1, 0, &off))
		return ERR_PTR(-EINVAL);
	*colon = '\0';
	gc = gpiochip_find(spec, match_label);
	*colon = ':';
	if (!gc)
		return ERR_PTR(-ENODEV);
	if (off >= gc->ngpio)
		return ERR_PTR(-ERANGE);
	return gpio_to_desc(gc->base + (int)off) ?: ERR_PTR(-ENODEV);
}

static ssize_t watch_write(struct file *f, const char __user *ubuf, size_t len, loff_t *ppos)
{
	struct gpio_desc *d[VSPI_MAX_WATCH];
	char specs[VSPI_MAX_WATCH][48];
	char *buf, *p, *tok;
	int n = 0, i;

	if (len > 256)
		return -EINVAL;
	buf = memdup_user_nul(ubuf, len);
	if (IS_ERR(buf))
		return PTR_ERR(buf);
	p = strim(buf);
	while ((tok = strsep(&p, ", \n")) != NULL) {
		if (!*tok)
			continue;
		if (n == VSPI_MAX_WATCH || strlen(tok) >= sizeof(specs[0])) {
			kfree(buf);
			return -EINVAL;
		}
		d[n] = watch_lookup(tok);
		if (IS_ERR(d[n])) {
			long e = PTR_ERR(d[n]);

			kfree(buf);
			return e;
		}
		strscpy(specs[n], tok, sizeof(specs[n]));
		n++;
	}
	kfree(buf);
	mutex_lock(&vs.lock);
	for (i = 0; i < n; i++) {
		vs.watch[i] = d[i];
		strscpy(vs.watch_spec[i], specs[i], sizeof(vs.watch_spec[i]));
	}
	vs.nwatch = n;
	mutex_unlock(&vs.lock);
	return len;
}

static int watch_show(struct seq_file *m, void *v)
{
	int i;

	mutex_lock(&vs.lock);
	for (i = 0; i < vs.nwatch; i++)
		seq_printf(m, "%s%s", i ? "," : "", vs.watch_spec[i]);
	seq_puts(m, "\n");
	mutex_unlock(&vs.lock);
	return 0;
}

static int watch_open(struct inode *inode, struct file *f)
{
	return single_open(f, watch_show, NULL);
}

static const struct file_operations watch_fops = {
	.owner = THIS_MODULE,
	.open = watch_open,
	.read = seq_read,
	.write = watch_write,
	.llseek = seq_lseek,
	.release = single_release,
};

/* ---- platform driver: the controller's parent device ------------------------------------ */

static int vspi_probe(struct platform_device *pdev)
{
	struct spi_board_info info = {
		.modalias = "dh2228fv", /* a name in spidev's id table */
		.max_speed_hz = max_hz,
		.mode = SPI_MODE_0,
	};
	struct spi_controller *ctlr;
	int ret;

	ctlr = devm_spi_alloc_master(&pdev->dev, 0);
	if (!ctlr)
		return -ENOMEM;
	ctlr->bus_num = (s16)bus;
	ctlr->num_chipselect = (u16)(cs + 1);
	ctlr->mode_bits = SPI_CPOL | SPI_CPHA | SPI_CS_HIGH | SPI_LSB_FIRST | SPI_3WIRE | SPI_NO_CS;
	ctlr->bits_per_word_mask = SPI_BPW_MASK(8) | SPI_BPW_MASK(16) | SPI_BPW_MASK(9);
	ctlr->min_speed_hz = 1000;
	ctlr->max_speed_hz = max_hz;
	ctlr->prepare_message = vspi_prepare_message;
	ctlr->set_cs = vspi_set_cs;
	ctlr->transfer_one = vspi_transfer_one;
	ret = devm_spi_register_controller(&pdev->dev, ctlr);
	if (ret)
		return ret;
	info.bus_num = bus;
	info.chip_select = (u16)cs;
	vspi_dev = spi_new_device(ctlr, &info);
	if (!vspi_dev)
		return -ENODEV;
	dev_info(&pdev->dev, "spi%d.%d (dh2228fv -> spidev), capacity %u bytes\n", bus, cs,
		 capacity);
	return 0;
}

static int vspi_remove(struct platform_device *pdev)
{
	if (vspi_dev)
		spi_unregister_device(vspi_dev);
	vspi_dev = NULL;
	return 0;
}

static struct platform_driver vspi_driver = {
	.probe = vspi_probe,
	.remove = vspi_remove,
	.driver = { .name = DRV_NAME },
};

static int __init vspi_init(void)
{
	int ret;

	if (bus < 0 || bus > 32767 || cs < 0 || cs > 255 || !capacity || !max_xfers)
		return -EINVAL;
	mutex_init(&vs.lock);
	vs.data = vzalloc(capacity);
	vs.xf = vzalloc(array_size(max_xfers, sizeof(*vs.xf)));
	if (!vs.data || !vs.xf) {
		ret = -ENOMEM;
		goto err_mem;
	}
	vspi_dir = debugfs_create_dir(DRV_NAME, NULL);
	debugfs_create_file("data", 0400, vspi_dir, NULL, &data_fops);
	debugfs_create_file("xfers", 0400, vspi_dir, NULL, &xfers_fops);
	debugfs_create_file("stats", 0400, vspi_dir, NULL, &stats_fops);
	debugfs_create_file("clear", 0200, vspi_dir, NULL, &clear_fops);
	debugfs_create_file("watch", 0600, vspi_dir, NULL, &watch_fops);

	ret = platform_driver_register(&vspi_driver);
	if (ret)
		goto err_dbg;
	vspi_pdev = platform_device_register_simple(DRV_NAME, -1, NULL, 0);
	if (IS_ERR(vspi_pdev)) {
		ret = PTR_ERR(vspi_pdev);
		goto err_drv;
	}
	if (!vspi_dev) { /* probe failed */
		ret = -ENODEV;
		goto err_dev;
	}
	return 0;

err_dev:
	platform_device_unregister(vspi_pdev);
err_drv:
	platform_driver_unregister(&vspi_driver);
err_dbg:
	debugfs_remove_recursive(vspi_dir);
err_mem:
	vfree(vs.xf);
	vfree(vs.data);
	return ret;
}

static void __exit vspi_exit(void)
{
	platform_device_unregister(vspi_pdev);
	platform_driver_unregister(&vspi_driver);
	debugfs_remove_recursive(vspi_dir);
	vfree(vs.xf);
	vfree(vs.data);
}

module_init(vspi_init);
module_exit(vspi_exit);
MODULE_DESCRIPTION("qshade virtual SPI controller (loopback + recorder) for spidev tests");
MODULE_AUTHOR("qshade");
MODULE_LICENSE("GPL");
