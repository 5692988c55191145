package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTimeoutPreemptively;
import static org.junit.jupiter.api.Assertions.assertTrue;
import static org.junit.jupiter.api.Assumptions.assumeTrue;

import java.io.ByteArrayOutputStream;
import java.io.RandomAccessFile;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.time.Duration;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.function.Executable;
import org.junit.jupiter.api.io.TempDir;

/**
 * Reading files and JSON text by the rules of spec/CONVENTIONS.md, section 8.1: what is not
 * a regular file or is too large, byte-order marks, bytes that are not UTF-8, duplicate keys,
 * nesting, numbers of any spelling, lone surrogates, messages without raw characters, and
 * joint values beyond 1e100.
 */
class HardeningTest {
    private static final Duration PROMPTLY = Duration.ofSeconds(20);
    private static final String JOINTS =
            "[{\"type\": \"revolute\", \"a\": 0.5, \"alpha\": 0.3, \"d\": 0.1, \"theta\": 0.0}, "
                    + "{\"type\": \"prismatic\", \"a\": 0.2, \"alpha\": -0.4, \"d\": D, \"theta\": 0.1}]";
    private static final String URDF = "<?xml version=\"1.0\"?>\n<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>"
            + "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"0.5 0 0\"/>"
            + "<axis xyz=\"0 0 1\"/></joint></robot>\n";

    /** A two-joint DH model whose second joint has {@code d} spelt as given. */
    private static String model(String d) {
        return "{\"dh\": {\"convention\": \"standard\", \"joints\": " + JOINTS.replace("D", d) + "}}";
    }

    /** The same two joints built in code, {@code d} given as a double. */
    private static Robot expected(double d) {
        return Robot.fromDh(
                List.of(DHJoint.revolute(0.5, 0.3, 0.1, 0), DHJoint.prismatic(0.2, -0.4, d, 0.1)),
                DHConvention.STANDARD,
                null,
                null);
    }

    private static DiffkinException assertCode(String code, Executable call, String... mentions) {
        DiffkinException e = assertThrows(DiffkinException.class, call, "expected " + code);
        assertEquals(code, e.code(), e.getMessage());
        for (String m : mentions) {
            assertTrue(e.getMessage().contains(m), "mentions " + m + ": " + e.getMessage());
        }
        return e;
    }

    private static void assertSame(Robot expected, Robot actual) {
        double[] q = {0.3, -0.2};
        assertArrayEquals(
                expected.fk(q, expected.newWorkspace(), new double[16]),
                actual.fk(q, actual.newWorkspace(), new double[16]),
                "T");
        for (Frame frame : Frame.values()) {
            assertArrayEquals(
                    expected.jacobian(q, frame, expected.newWorkspace(), new double[12]),
                    actual.jacobian(q, frame, actual.newWorkspace(), new double[12]),
                    "J " + frame);
        }
    }

    private static byte[] concat(byte[]... parts) {
        ByteArrayOutputStream out = new ByteArrayOutputStream();
        for (byte[] part : parts) {
            out.writeBytes(part);
        }
        return out.toByteArray();
    }

    private static final byte[] BOM = {(byte) 0xef, (byte) 0xbb, (byte) 0xbf};

    @Test
    void aDirectoryIsNoFile(@TempDir Path dir) throws Exception {
        Path json = Files.createDirectory(dir.resolve("arm.json"));
        Path urdf = Files.createDirectory(dir.resolve("arm.urdf"));
        assertCode(
                "io_error", () -> ModelLoader.load(json), json.toString(), "expected a regular file, got a directory");
        assertCode(
                "io_error", () -> ModelLoader.load(urdf), urdf.toString(), "expected a regular file, got a directory");
    }

    @Test
    void aDeviceIsRefusedPromptly(@TempDir Path dir) throws Exception {
        Path zero = Path.of("/dev/zero");
        assumeTrue(Files.exists(zero), "no /dev/zero");
        Path link = Files.createSymbolicLink(dir.resolve("zero.urdf"), zero);
        Path model = dir.resolve("arm.json");
        Files.writeString(model, "{\"urdf\": {\"path\": \"zero.urdf\"}}");
        assertTimeoutPreemptively(PROMPTLY, () -> {
            assertCode("io_error", () -> ModelLoader.load(zero), "/dev/zero", "a character device");
            assertCode("io_error", () -> ModelLoader.load(link), link.toString(), "a character device");
            assertCode("io_error", () -> ModelLoader.load(model), "urdf.path", "zero.urdf", "a character device");
        });
    }

    @Test
    void aFifoIsRefusedPromptly(@TempDir Path dir) throws Exception {
        Path fifo = dir.resolve("arm.json");
        Process mkfifo;
        try {
            mkfifo = new ProcessBuilder("mkfifo", fifo.toString()).inheritIO().start();
        } catch (java.io.IOException e) {
            mkfifo = null;
        }
        assumeTrue(mkfifo != null && mkfifo.waitFor() == 0, "no mkfifo");
        Path urdf = Files.createSymbolicLink(dir.resolve("arm.urdf"), fifo);
        assertTimeoutPreemptively(PROMPTLY, () -> {
            assertCode("io_error", () -> ModelLoader.load(fifo), fifo.toString(), "a FIFO");
            assertCode("io_error", () -> ModelLoader.load(urdf), urdf.toString(), "a FIFO");
        });
    }

    @Test
    void aFileOver64MiBIsRefused(@TempDir Path dir) throws Exception {
        for (String name : List.of("big.json", "big.urdf")) {
            Path big = dir.resolve(name);
            try (RandomAccessFile file = new RandomAccessFile(big.toFile(), "rw")) {
                file.setLength(ModelLoader.MAX_FILE_BYTES + 1);
            }
            assertTimeoutPreemptively(
                    PROMPTLY,
                    () -> assertCode(
                            "io_error",
                            () -> ModelLoader.load(big),
                            big.toString(),
                            "at most 64 MiB",
                            String.valueOf(ModelLoader.MAX_FILE_BYTES + 1)));
        }
        assertEquals(64L * 1024 * 1024, ModelLoader.MAX_FILE_BYTES);
    }

    @Test
    void oneByteOrderMarkIsSkipped(@TempDir Path dir) throws Exception {
        Path json = dir.resolve("arm.json");
        Files.write(json, concat(BOM, model("0.25").getBytes(StandardCharsets.UTF_8)));
        assertSame(expected(0.25), ModelLoader.load(json));
        assertSame(expected(0.25), ModelLoader.loadJson("\uFEFF" + model("0.25"), "bom.json"));
        assertCode("json_syntax", () -> ModelLoader.loadJson("\uFEFF\uFEFF" + model("0.25"), "bom.json"), "bom.json");

        Path urdf = dir.resolve("arm.urdf");
        Files.write(urdf, concat(BOM, URDF.getBytes(StandardCharsets.UTF_8)));
        Robot plain = ModelLoader.loadUrdf(URDF, null, null, "plain.urdf");
        double[] q = {0.7};
        assertArrayEquals(
                plain.fk(q, plain.newWorkspace(), new double[16]),
                ModelLoader.load(urdf).fk(q, plain.newWorkspace(), new double[16]));
        assertEquals(
                1, ModelLoader.loadUrdf("\uFEFF" + URDF, null, null, "bom.urdf").dof());
        assertCode("xml_syntax", () -> ModelLoader.loadUrdf("\uFEFF\uFEFF" + URDF, null, null, "bom.urdf"), "bom.urdf");
    }

    @Test
    void bytesThatAreNotUtf8(@TempDir Path dir) throws Exception {
        String text = model("0.25").replace("\"standard\"", "\"stand\u0001ard\"");
        byte[] json = text.getBytes(StandardCharsets.UTF_8);
        int at = text.indexOf('\u0001');
        json[at] = (byte) 0xff;
        Path file = dir.resolve("arm.json");
        Files.write(file, json);
        DiffkinException e = assertCode(
                "json_syntax", () -> ModelLoader.load(file), file.toString(), "not UTF-8", "byte " + at, "0xff");
        assertFalse(e.getMessage().contains("\uFFFD"), e.getMessage());

        byte[] urdf = URDF.replace("name=\"r\"", "name=\"\u0001\"").getBytes(StandardCharsets.UTF_8);
        urdf[URDF.indexOf("name=\"r\"") + 6] = (byte) 0xc3;
        Path urdfFile = dir.resolve("arm.urdf");
        Files.write(urdfFile, urdf);
        assertCode("xml_syntax", () -> ModelLoader.load(urdfFile), urdfFile.toString(), "not UTF-8", "0xc3");
    }

    @Test
    void aKeyGivenTwiceIsNamed() {
        String twice = model("0.25").replace("\"a\": 0.2", "\"a\": 0.2, \"a\": 0.9");
        assertCode(
                "json_syntax",
                () -> ModelLoader.loadJson(twice, "twice.json"),
                "twice.json",
                "\"a\"",
                "twice",
                "line 1");
        assertCode(
                "json_syntax",
                () -> ModelLoader.loadJson("{\"name\": \"x\", \"name\": \"x\", \"dh\": {}}", "twice.json"),
                "\"name\"");
    }

    @Test
    void nestingDeeperThan64IsRefused() {
        // The model object is level 1: 63 arrays below it nest 64 deep, 64 arrays 65 deep.
        String deep64 = "{\"source\": " + "[".repeat(63) + "]".repeat(63) + "}";
        String deep65 = "{\"source\": " + "[".repeat(64) + "]".repeat(64) + "}";
        assertCode("wrong_type", () -> ModelLoader.loadJson(deep64, "deep.json"), "source", "expected a string");
        assertCode("json_syntax", () -> ModelLoader.loadJson(deep65, "deep.json"), "deep.json", "64 levels");
        String objects = "{\"a\": ".repeat(65) + "1" + "}".repeat(65);
        assertCode("json_syntax", () -> ModelLoader.loadJson(objects, "deep.json"), "64 levels");
        String huge = "[".repeat(1_000_000) + "]".repeat(1_000_000);
        assertTimeoutPreemptively(
                PROMPTLY, () -> assertCode("json_syntax", () -> ModelLoader.loadJson(huge, "deep.json"), "64 levels"));
        assertEquals(64, ModelLoader.MAX_DEPTH);
    }

    @Test
    void everyNumberReadsAsTheNearestDouble() {
        assertSame(expected(0), ModelLoader.loadJson(model("1e-2147483649"), "tiny.json"));
        assertSame(expected(0), ModelLoader.loadJson(model("-1e-400"), "tiny.json"));
        assertSame(expected(2), ModelLoader.loadJson(model("2"), "integer.json"));
        assertSame(expected(0.25), ModelLoader.loadJson(model("0.25" + "0".repeat(5000) + "1"), "long.json"));
        assertSame(expected(0.25), ModelLoader.loadJson(model("25" + "0".repeat(4998) + "e-5000"), "long.json"));
        assertSame(expected(1e24), ModelLoader.loadJson(model("1000000000000000000000001"), "integer.json"));
        // 2^53 + 1 lies halfway between two doubles: ties go to the even one, 2^53.
        assertSame(expected(9007199254740992.0), ModelLoader.loadJson(model("9007199254740993"), "tie.json"));
        assertSame(expected(9007199254740992.0), ModelLoader.loadJson(model("9007199254740993.0"), "tie.json"));
        assertSame(
                expected(9007199254740994.0), ModelLoader.loadJson(model("9007199254740993.0000000001"), "tie.json"));
    }

    @Test
    void aNumberBeyondTheDoubleRangeIsNonFinite() {
        assertCode(
                "non_finite",
                () -> ModelLoader.loadJson(model("1e2147483648"), "big.json"),
                "dh.joints[1].d",
                "got 1e2147483648,");
        assertCode(
                "non_finite", () -> ModelLoader.loadJson(model("-1e400"), "big.json"), "dh.joints[1].d", "got -1e400,");
        assertCode(
                "non_finite",
                () -> ModelLoader.loadJson(model("9".repeat(400)), "big.json"),
                "dh.joints[1].d",
                "(400 digits)");
        assertCode(
                "non_finite",
                () -> ModelLoader.loadJson(model("1".repeat(5000)), "big.json"),
                "dh.joints[1].d",
                "(5000 digits)");
        assertCode(
                "non_finite", () -> ModelLoader.loadJson(model("1".repeat(5000) + ".5"), "big.json"), "dh.joints[1].d");
        String millions = "7".repeat(5_000_000);
        assertTimeoutPreemptively(
                PROMPTLY,
                () -> assertCode(
                        "non_finite", () -> ModelLoader.loadJson(model(millions), "big.json"), "dh.joints[1].d"));
    }

    @Test
    void loneSurrogatesAreRefused() {
        assertCode(
                "json_syntax",
                () -> ModelLoader.loadJson(
                        "{\"name\": \"\\ud800\", " + model("0").substring(1), "s.json"),
                "s.json",
                "lone surrogate",
                "\\ud800");
        assertCode(
                "json_syntax",
                () -> ModelLoader.loadJson(
                        "{\"name\": \"x\\udc00y\", " + model("0").substring(1), "s.json"),
                "lone surrogate");
        assertCode(
                "json_syntax",
                () -> ModelLoader.loadJson("{\"\\ud83d\": 1, " + model("0").substring(1), "s.json"),
                "lone surrogate");
        assertCode(
                "json_syntax",
                () -> ModelLoader.loadJson(
                        "{\"name\": \"\ud800\", " + model("0").substring(1), "s.json"),
                "lone surrogate");
        assertEquals(
                "\ud83d\ude00",
                ModelLoader.loadJson(
                                "{\"name\": \"\\ud83d\\ude00\", " + model("0").substring(1), "s.json")
                        .name());
    }

    @Test
    void messagesQuoteWithoutRawCharacters() {
        DiffkinException e = assertCode(
                "unknown_field",
                () -> ModelLoader.loadJson(model("0").replace("\"alpha\": 0.3", "\"alph\u00e4\": 0.3"), "m.json"),
                "\"alph\\u00e4\"");
        assertTrue(e.getMessage().chars().allMatch(c -> c >= 0x20 && c < 0x7f), e.getMessage());
        e = assertCode("json_syntax", () -> ModelLoader.loadJson("{\"name\": \"x\"} \u00e4\u0007", "m.json"), "m.json");
        assertTrue(e.getMessage().chars().allMatch(c -> c >= 0x20 && c < 0x7f), e.getMessage());
        e = assertCode(
                "unknown_convention",
                () -> ModelLoader.loadJson(model("0").replace("standard", "st\\\"and\\n"), "m.json"),
                "\"st\\\"and\\u000a\"");
        assertEquals("\"a\\\\b\"", Names.quote("a\\b"));
    }

    @Test
    void jointValuesBeyond1e100AreOutOfRange() {
        Robot robot = expected(0.1);
        Workspace ws = robot.newWorkspace();
        for (double big : new double[] {1e300, -2e100, Math.nextUp(1e100), -Double.MAX_VALUE}) {
            double[] q = {0.1, big};
            assertCode("out_of_range", () -> robot.fk(q, ws, new double[16]), "q[1]", "1e100");
            assertCode("out_of_range", () -> robot.frames(q, ws, new double[48]), "q[1]");
            assertCode(
                    "out_of_range",
                    () -> robot.fkJacobian(q, Frame.SPACE, Order.WV, ws, new double[16], new double[12]),
                    "q[1]");
            for (Frame frame : Frame.values()) {
                assertCode("out_of_range", () -> robot.jacobian(q, frame, ws, new double[12]), "q[1]");
            }
            double[] first = {big, 0};
            assertCode("out_of_range", () -> robot.fk(first, ws, new double[16]), "q[0] (joint 0)");
        }
        assertCode(
                "non_finite", () -> robot.fk(new double[] {0, Double.POSITIVE_INFINITY}, ws, new double[16]), "q[1]");
        double[] T = robot.fk(new double[] {1e100, -1e100}, ws, new double[16]);
        for (double x : T) {
            assertTrue(Double.isFinite(x), "a joint value of 1e100 is accepted and gives a finite pose");
        }
    }
}
