package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.fail;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import com.fasterxml.jackson.databind.node.ArrayNode;
import com.fasterxml.jackson.databind.node.ObjectNode;
import java.io.IOException;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import java.util.Random;
import java.util.concurrent.ExecutionException;
import java.util.concurrent.ExecutorService;
import java.util.concurrent.Executors;
import java.util.concurrent.Future;
import java.util.concurrent.TimeUnit;
import java.util.concurrent.TimeoutException;
import java.util.concurrent.atomic.AtomicReference;
import java.util.regex.Matcher;
import java.util.regex.Pattern;
import java.util.stream.Stream;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;

/**
 * Mutation fuzzing of the three readers: model JSON text ({@link ModelLoader#loadJson}), URDF
 * text ({@link ModelLoader#loadUrdf}, between the root and the only leaf and between the
 * first two links the text names) and conformance requests ({@link Conformance#respond(byte[])}).
 * Seeds are the texts of spec/vectors/invalid, models/, the URDFs under spec/ and
 * spec/vectors/requests (cpp/fuzz/seeds.py gives the C++ and Python fuzzers the same); a
 * seeded random mutator flips, inserts and deletes bytes, inserts tokens and splices seeds.
 * A {@link DiffkinException} is the expected refusal; any other exception or error (a
 * StackOverflowError included), a non-finite result from an accepted input, or an input that
 * takes longer than {@value #INPUT_SECONDS} s fails with the input printed, escaped.
 * {@code -Ddiffkin.fuzz.iterations=N} sets the inputs per reader (default
 * {@value #DEFAULT_ITERATIONS}), {@code -Ddiffkin.fuzz.seed=S} the random seed.
 */
class FuzzTest {
    private static final ObjectMapper JSON = new ObjectMapper();
    private static final int DEFAULT_ITERATIONS = 20000;
    private static final long INPUT_SECONDS = 10;
    private static final String[] TOKENS = {
        "{",
        "}",
        "[",
        "]",
        ",",
        ":",
        "\"",
        "\\",
        "\\u",
        "\\ud800",
        "\\u0000",
        "null",
        "true",
        "false",
        "0",
        "-0",
        "1e999",
        "1e-999",
        "-1e308",
        "1e100",
        "1.0000000000000002",
        "123456789012345678901234567890",
        "NaN",
        "Infinity",
        "\"\"",
        "[]",
        "{}",
        "[[",
        "]]",
        "\"q\"",
        "\"model\"",
        "\"frames\"",
        "\"link\"",
        "\"dh\"",
        "\"poe\"",
        "\"urdf\"",
        "\"mimic\"",
        "\"joint\"",
        "\"limits\"",
        "\"screws\"",
        "\"M\"",
        "\"base\"",
        "\"tool\"",
        "\"revolute\"",
        "\"prismatic\"",
        "\"deg\"",
        "\"modified\"",
        "\"body\"",
        "<",
        ">",
        "/>",
        "</",
        "<!--",
        "-->",
        "<![CDATA[",
        "]]>",
        "&amp;",
        "&#0;",
        "&#x110000;",
        "&bogus;",
        "<link name=\"x\"/>",
        "<joint name=\"j\" type=\"revolute\">",
        "</joint>",
        "<parent link=\"x\"/>",
        "<child link=\"x\"/>",
        "<axis xyz=\"0 0 0\"/>",
        "<origin xyz=\"0,5 0 0\" rpy=\"nan 0 0\"/>",
        "<mimic joint=\"j\" multiplier=\"1e308\"/>",
        "<limit lower=\"1\" upper=\"-1\"/>",
        "type=\"floating\"",
        "\uFEFF",
        "\u00e9",
        "\uD83D\uDE00",
        "\u0000",
        "\n",
        "\t",
    };

    private static final List<byte[]> MODELS = new ArrayList<>();
    private static final List<byte[]> URDFS = new ArrayList<>();
    private static final List<byte[]> REQUESTS = new ArrayList<>();

    @BeforeAll
    static void seeds() throws IOException {
        Path repo = Fixtures.repo();
        List<JsonNode> modelObjects = new ArrayList<>();
        for (Path file : jsonFiles(repo.resolve("spec/vectors/invalid"))) {
            for (JsonNode c : JSON.readTree(file.toFile()).get("cases")) {
                JsonNode input = c.get("input");
                if (input != null) {
                    MODELS.add(utf8(input.isTextual() ? input.textValue() : JSON.writeValueAsString(input)));
                    if (input.isObject()) {
                        modelObjects.add(input);
                    }
                }
                if (c.has("urdf")) {
                    URDFS.add(utf8(c.get("urdf").textValue()));
                }
            }
        }
        for (Path file : jsonFiles(repo.resolve("models"))) {
            MODELS.add(Files.readAllBytes(file));
            modelObjects.add(JSON.readTree(file.toFile()));
        }
        for (Path file : jsonFiles(repo.resolve("spec/vectors/requests"))) {
            for (JsonNode c : JSON.readTree(file.toFile()).get("cases")) {
                REQUESTS.add(utf8(c.get("request").textValue()));
            }
        }
        for (JsonNode model : modelObjects) {
            REQUESTS.add(utf8(JSON.writeValueAsString(request(model))));
        }
        try (Stream<Path> files = Files.walk(repo.resolve("spec"))) {
            for (Path file :
                    files.filter(p -> p.toString().endsWith(".urdf")).sorted().toList()) {
                URDFS.add(Files.readAllBytes(file));
            }
        }
        assertFalse(MODELS.isEmpty() || URDFS.isEmpty() || REQUESTS.isEmpty(), "no seeds found under " + repo);
    }

    @Test
    void modelText() throws Exception {
        fuzz(
                MODELS,
                1,
                bytes -> evaluate(ModelLoader.loadJson(ModelLoader.utf8(bytes, "<fuzz>", "json_syntax"), "<fuzz>")));
    }

    @Test
    void urdfText() throws Exception {
        fuzz(URDFS, 2, bytes -> {
            String text = ModelLoader.utf8(bytes, "<fuzz>", "xml_syntax");
            List<Runnable> reads = new ArrayList<>();
            reads.add(() -> evaluate(ModelLoader.loadUrdf(text, null, null, "<fuzz>")));
            List<String> links = firstLinks(text);
            if (links.size() == 2) {
                reads.add(() -> evaluate(ModelLoader.loadUrdf(text, links.get(0), links.get(1), "<fuzz>")));
                reads.add(() -> evaluate(ModelLoader.loadUrdf(text, links.get(1), links.get(0), "<fuzz>")));
            }
            for (Runnable read : reads) { // each read refused or accepted on its own
                try {
                    read.run();
                } catch (DiffkinException expected) {
                    continue;
                }
            }
        });
    }

    @Test
    void conformanceRequest() throws Exception {
        fuzz(REQUESTS, 3, bytes -> {
            ObjectNode response = Conformance.respond(bytes);
            requireFinite(response, "response");
        });
    }

    /** One reader: a body that may throw only DiffkinException. */
    private interface Reader {
        void read(byte[] input);
    }

    /** Runs {@code reader} on the seeds and on mutants of them, failing on the first finding. */
    private static void fuzz(List<byte[]> seeds, long salt, Reader reader) throws Exception {
        int iterations = Integer.getInteger("diffkin.fuzz.iterations", DEFAULT_ITERATIONS);
        Random random = new Random(Long.getLong("diffkin.fuzz.seed", 15L) * 31 + salt);
        AtomicReference<byte[]> current = new AtomicReference<>();
        AtomicReference<Throwable> finding = new AtomicReference<>();
        ExecutorService thread = Executors.newSingleThreadExecutor(r -> {
            Thread t = new Thread(null, r, "fuzz", 1 << 20);
            t.setDaemon(true);
            return t;
        });
        try {
            List<byte[]> corpus = new ArrayList<>(seeds);
            for (int k = 0; k < seeds.size() + iterations; k++) {
                byte[] input = k < seeds.size() ? seeds.get(k) : mutate(corpus, random);
                current.set(input);
                Future<?> run = thread.submit(() -> {
                    try {
                        reader.read(input);
                    } catch (DiffkinException expected) {
                        return;
                    } catch (Throwable t) { // a finding, StackOverflowError and OutOfMemoryError included
                        finding.set(t);
                    }
                });
                try {
                    run.get(INPUT_SECONDS, TimeUnit.SECONDS);
                } catch (TimeoutException e) {
                    run.cancel(true);
                    fail("no answer within " + INPUT_SECONDS + " s for the input " + escape(input));
                } catch (ExecutionException e) {
                    throw new AssertionError("the harness failed on " + escape(input), e.getCause());
                }
                if (finding.get() != null) {
                    throw new AssertionError(finding.get() + " for the input " + escape(input), finding.get());
                }
                if (k >= seeds.size() && corpus.size() < 4 * seeds.size() + 256 && random.nextInt(8) == 0) {
                    corpus.add(input); // mutants breed too, for deeper changes
                }
            }
        } finally {
            thread.shutdownNow();
        }
    }

    /** A mutant of a corpus entry: one to four byte flips, insertions, deletions, tokens or splices. */
    static byte[] mutate(List<byte[]> corpus, Random random) {
        byte[] data = corpus.get(random.nextInt(corpus.size()));
        for (int steps = 1 + random.nextInt(4); steps > 0; steps--) {
            int at = data.length == 0 ? 0 : random.nextInt(data.length + 1);
            switch (random.nextInt(7)) {
                case 0 -> {
                    if (data.length > 0) {
                        data = data.clone();
                        data[Math.min(at, data.length - 1)] ^= (byte) (1 << random.nextInt(8));
                    }
                }
                case 1 -> data = insert(data, at, new byte[] {(byte) random.nextInt(256)});
                case 2 -> {
                    int length = Math.min(data.length - Math.min(at, data.length), 1 + random.nextInt(16));
                    data = splice(data, at, length, new byte[0]);
                }
                case 3, 4 -> data = insert(data, at, utf8(TOKENS[random.nextInt(TOKENS.length)]));
                case 5 -> { // this text up to `at`, another from one of its points on
                    byte[] other = corpus.get(random.nextInt(corpus.size()));
                    int from = other.length == 0 ? 0 : random.nextInt(other.length);
                    data = splice(data, at, data.length - at, java.util.Arrays.copyOfRange(other, from, other.length));
                }
                default -> { // a piece of the text repeated
                    int length = Math.min(data.length - Math.min(at, data.length), 1 + random.nextInt(64));
                    byte[] piece = java.util.Arrays.copyOfRange(data, at, at + length);
                    for (int times = random.nextInt(8); times > 0; times--) {
                        data = insert(data, at, piece);
                    }
                }
            }
        }
        return data;
    }

    private static byte[] insert(byte[] data, int at, byte[] piece) {
        return splice(data, at, 0, piece);
    }

    /** {@code data} with {@code length} bytes from {@code at} replaced by {@code piece}. */
    private static byte[] splice(byte[] data, int at, int length, byte[] piece) {
        at = Math.min(at, data.length);
        length = Math.max(0, Math.min(length, data.length - at));
        byte[] out = new byte[data.length - length + piece.length];
        System.arraycopy(data, 0, out, 0, at);
        System.arraycopy(piece, 0, out, at, piece.length);
        System.arraycopy(data, at + length, out, at + piece.length, data.length - at - length);
        return out;
    }

    /** FK and the three Jacobians of an accepted robot at q = 0 and q_i = 0.1 (i + 1), each finite. */
    private static void evaluate(Robot robot) {
        Workspace ws = robot.newWorkspace();
        int n = robot.dof();
        for (int k = 0; k < 2; k++) {
            double[] q = new double[n];
            for (int i = 0; k == 1 && i < n; i++) {
                q[i] = 0.1 * (i + 1);
            }
            requireFinite(robot.fk(q, ws, new double[16]), "fk");
            for (Frame frame : Frame.values()) {
                requireFinite(robot.jacobian(q, frame, ws, new double[6 * n]), "jacobian " + frame);
            }
        }
    }

    private static void requireFinite(double[] values, String what) {
        for (double v : values) {
            if (!Double.isFinite(v)) {
                throw new IllegalStateException(what + ": a non-finite entry from finite input");
            }
        }
    }

    private static void requireFinite(JsonNode node, String what) {
        if (node.isNumber() && !Double.isFinite(node.doubleValue())) {
            throw new IllegalStateException(what + ": a non-finite number in the response");
        }
        node.forEach(child -> requireFinite(child, what));
    }

    /** The first two names of {@code <link name=...>} in the text, found by a plain scan. */
    private static List<String> firstLinks(String text) {
        List<String> names = new ArrayList<>();
        Matcher m = Pattern.compile("<link[^>]*?name=(\"([^\"]*)\"|'([^']*)')").matcher(text);
        while (names.size() < 2 && m.find()) {
            names.add(m.group(2) != null ? m.group(2) : m.group(3));
        }
        return names;
    }

    /** A request for a model object: its case's q when given, else q = 0 and q_i = 0.1 (i + 1). */
    private static ObjectNode request(JsonNode model) {
        ObjectNode request = JSON.createObjectNode();
        request.set("model", model);
        ArrayNode qs = request.putArray("q");
        int n = dof(model);
        ArrayNode zero = qs.addArray();
        ArrayNode ramp = qs.addArray();
        for (int i = 0; i < n; i++) {
            zero.add(0.0);
            ramp.add(0.1 * (i + 1));
        }
        return request;
    }

    /** The joint variables of a model object (its joints without a mimic), 1 when it cannot be told. */
    private static int dof(JsonNode model) {
        JsonNode joints = model.path("dh").path("joints");
        if (!joints.isArray()) {
            joints = model.path("poe").path("joints");
            if (!joints.isArray()) {
                JsonNode screws = model.path("poe").path("screws");
                return screws.isArray() ? screws.size() : 1;
            }
        }
        int n = 0;
        for (JsonNode joint : joints) {
            n += joint.has("mimic") ? 0 : 1;
        }
        return n;
    }

    private static List<Path> jsonFiles(Path folder) throws IOException {
        try (Stream<Path> files = Files.list(folder)) {
            return files.filter(p -> p.toString().endsWith(".json")).sorted().toList();
        }
    }

    private static byte[] utf8(String text) {
        return text.getBytes(StandardCharsets.UTF_8);
    }

    /** The bytes quoted: printable ASCII as it is, a newline as \n, every other byte as \xHH. */
    static String escape(byte[] input) {
        StringBuilder out = new StringBuilder("\"");
        for (byte b : input) {
            int c = b & 0xff;
            if (c == '"' || c == '\\') {
                out.append('\\').append((char) c);
            } else if (c >= 0x20 && c < 0x7f) {
                out.append((char) c);
            } else if (c == '\n') {
                out.append("\\n");
            } else {
                out.append(String.format("\\x%02x", c));
            }
        }
        return out.append("\" (").append(input.length).append(" bytes)").toString();
    }
}
