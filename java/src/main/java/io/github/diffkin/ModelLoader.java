package io.github.diffkin;

import com.fasterxml.jackson.core.JsonFactory;
import com.fasterxml.jackson.core.JsonLocation;
import com.fasterxml.jackson.core.JsonParser;
import com.fasterxml.jackson.core.JsonProcessingException;
import com.fasterxml.jackson.core.JsonToken;
import com.fasterxml.jackson.core.StreamReadConstraints;
import com.fasterxml.jackson.core.json.JsonReadFeature;
import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import com.fasterxml.jackson.databind.node.ArrayNode;
import com.fasterxml.jackson.databind.node.BigIntegerNode;
import com.fasterxml.jackson.databind.node.BooleanNode;
import com.fasterxml.jackson.databind.node.DoubleNode;
import com.fasterxml.jackson.databind.node.IntNode;
import com.fasterxml.jackson.databind.node.LongNode;
import com.fasterxml.jackson.databind.node.NullNode;
import com.fasterxml.jackson.databind.node.ObjectNode;
import com.fasterxml.jackson.databind.node.TextNode;
import java.io.IOException;
import java.io.InputStream;
import java.io.UncheckedIOException;
import java.math.BigInteger;
import java.net.URL;
import java.nio.ByteBuffer;
import java.nio.CharBuffer;
import java.nio.charset.CharsetDecoder;
import java.nio.charset.CoderResult;
import java.nio.charset.CodingErrorAction;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.InvalidPathException;
import java.nio.file.Path;
import java.nio.file.attribute.BasicFileAttributes;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.Iterator;
import java.util.List;
import java.util.Optional;
import java.util.Set;
import java.util.stream.Stream;

/**
 * The {@code io} module: reads model files (spec/CONVENTIONS.md, section 8) strictly, URDF
 * files (section 6.4) and the built-in models by name, writes any robot back as a model or a
 * URDF, and reports every problem with a code of section 9 and a message naming the source,
 * the field path (for example {@code dh.joints[2].alpha}), what was expected and what came.
 *
 * <p>With {@code "angle_unit": "deg"} the DH angles {@code alpha} and {@code theta}, and the
 * limits and mimic offsets of revolute joints, are converted to radians; joint values
 * {@code q} are always radians.
 */
public final class ModelLoader {
    /** The largest model file or URDF that is read, in bytes (spec/CONVENTIONS.md, section 8.1). */
    public static final long MAX_FILE_BYTES = 64L << 20;
    /** The deepest nesting of arrays and objects in JSON text (section 8.1). */
    public static final int MAX_DEPTH = 64;

    /** Writes models; {@link #parse} reads them. */
    private static final ObjectMapper JSON = new ObjectMapper();
    /**
     * Tokens of strict JSON. Jackson's own limits on numbers and strings are lifted: the
     * text is bounded by the file size, numbers are rounded by {@link #parse}, and nesting
     * is refused by it beyond {@link #MAX_DEPTH}.
     */
    private static final JsonFactory TOKENS = JsonFactory.builder()
            .disable(JsonReadFeature.ALLOW_NON_NUMERIC_NUMBERS)
            .streamReadConstraints(StreamReadConstraints.builder()
                    .maxNestingDepth(MAX_DEPTH + 1)
                    .maxNumberLength(Integer.MAX_VALUE)
                    .maxStringLength(Integer.MAX_VALUE)
                    .maxNameLength(Integer.MAX_VALUE)
                    .build())
            .build();

    private static final Set<String> MODEL_FIELDS =
            Set.of("name", "source", "angle_unit", "dh", "poe", "urdf", "base", "tool");
    private static final Set<String> DH_FIELDS = Set.of("convention", "joints", "off_chain");
    private static final Set<String> JOINT_FIELDS =
            Set.of("type", "a", "alpha", "d", "theta", "name", "limits", "mimic");
    private static final Set<String> POE_FIELDS = Set.of("form", "screws", "M", "joints", "off_chain");
    private static final Set<String> POE_JOINT_FIELDS = Set.of("name", "limits", "mimic");
    private static final Set<String> MIMIC_FIELDS = Set.of("joint", "multiplier", "offset");
    private static final Set<String> OFF_CHAIN_FIELDS = Set.of("name", "type", "limits");
    private static final Set<String> URDF_FIELDS = Set.of("path", "base", "tip");
    private static final JointType[] DH_JOINT_TYPES = {JointType.REVOLUTE, JointType.PRISMATIC};

    /** The system property that names the folder of the built-in models. */
    public static final String MODELS_DIR_PROPERTY = "diffkin.models.dir";
    /** The environment variable that names it when the property is not set. */
    public static final String MODELS_DIR_ENV = "DIFFKIN_MODELS_DIR";
    /** Where the built-in models lie inside the jar, with their list {@code index}. */
    private static final String MODELS_RESOURCE = "/io/github/diffkin/models/";

    private ModelLoader() {}

    /**
     * {@link #load(Path, String, String)} with the default links of a URDF.
     *
     * @param path a model file (UTF-8 JSON) or a URDF ({@code .urdf}, {@code .xml})
     * @return the robot it describes
     */
    public static Robot load(Path path) {
        return load(path, null, null);
    }

    /**
     * A robot from a model file, whose relative URDF paths resolve against its folder, or
     * from a URDF ({@code .urdf}, {@code .xml}): the chain from link {@code base} to link
     * {@code tip}. The file, and a URDF that a model file names, must be a regular file (after
     * following links) of at most {@link #MAX_FILE_BYTES} in UTF-8, one leading byte-order
     * mark allowed (spec/CONVENTIONS.md, section 8.1).
     *
     * @param path a model file (UTF-8 JSON) or a URDF
     * @param base a URDF's base link; null or empty for its only root
     * @param tip  a URDF's tip link; null or empty for the only leaf below {@code base}
     * @return the robot it describes
     * @throws DiffkinException {@code io_error} when it cannot be read, is not a regular file
     *                          (a directory, a FIFO, a device) or is larger, {@code json_syntax}
     *                          or {@code xml_syntax} when it is not UTF-8, {@code wrong_type}
     *                          for links given with a model file, or any code of section 9
     *                          for its content, the message starting with the path
     */
    public static Robot load(Path path, String base, String tip) {
        String name = path.getFileName() == null ? "" : path.getFileName().toString();
        if (name.endsWith(".urdf") || name.endsWith(".xml")) {
            return Urdf.read(read(path, "xml_syntax"), base, tip, path.toString());
        }
        String text = read(path, "json_syntax");
        if (given(base) || given(tip)) {
            throw new DiffkinException("wrong_type", path + ": base and tip links apply to URDF files only");
        }
        return loadJson(text, path.toString(), path.getParent());
    }

    /**
     * {@link #load(String, String, String)} with the default links of a URDF.
     *
     * @param pathOrName a file, or the name of a built-in model such as {@code "puma560"}
     * @return the robot it describes
     */
    public static Robot load(String pathOrName) {
        return load(pathOrName, null, null);
    }

    /**
     * A robot from a file, as {@link #load(Path, String, String)}, or from a built-in model:
     * a name with no folder and no extension that is not an existing file loads that model
     * of {@link #models()}, from the jar (or from {@link #modelsDir()} when one is set).
     *
     * @param pathOrName a file, or a name of {@link #models()}
     * @param base       a URDF's base link, or null
     * @param tip        a URDF's tip link, or null
     * @return the robot it describes
     * @throws DiffkinException {@code io_error} for a file that cannot be read or an unknown
     *                          name (listing the built-in names), and the codes of
     *                          {@link #load(Path, String, String)}
     */
    public static Robot load(String pathOrName, String base, String tip) {
        Path path = path(pathOrName, null);
        String file = path.getFileName() == null ? "" : path.getFileName().toString();
        if (path.getParent() != null || file.lastIndexOf('.') > 0 || Files.exists(path)) {
            return load(path, base, tip);
        }
        Optional<Path> dir = modelsDir();
        if (dir.isPresent()) {
            path = dir.get().resolve(pathOrName + ".json");
            if (Files.exists(path)) {
                return load(path, base, tip);
            }
        } else if (models().contains(pathOrName)) {
            if (given(base) || given(tip)) {
                throw new DiffkinException("wrong_type", pathOrName + ": base and tip links apply to URDF files only");
            }
            URL resource = ModelLoader.class.getResource(MODELS_RESOURCE + pathOrName + ".json");
            return loadJson(resourceText(resource), resource.toString(), null);
        }
        throw new DiffkinException(
                "io_error",
                pathOrName + ": no such file or built-in model; built-in models: " + String.join(", ", models()));
    }

    /**
     * {@link #loadJson(String, String, Path)} with relative URDF paths resolved against the
     * working directory.
     *
     * @param text   the JSON text of a model
     * @param source what to call it in messages (a file name), or null
     * @return the robot it describes
     */
    public static Robot loadJson(String text, String source) {
        return loadJson(text, source, null);
    }

    /**
     * A robot from the JSON text of a model, read by the rules of spec/CONVENTIONS.md,
     * section 8.1: one leading byte-order mark is skipped; a key given twice, nesting deeper
     * than {@link #MAX_DEPTH} or a lone surrogate is {@code json_syntax}; every number reads
     * as the nearest double, one beyond the double range being {@code non_finite}.
     *
     * @param text    the JSON text of a model
     * @param source  what to call it in messages (a file name), or null
     * @param baseDir the folder a relative {@code urdf.path} resolves against; null for the
     *                working directory
     * @return the robot it describes
     * @throws DiffkinException a code of section 9
     */
    public static Robot loadJson(String text, String source, Path baseDir) {
        return fromTree(parse(text, source), Where.root(source), baseDir);
    }

    /**
     * A robot from URDF text (section 6.4): the chain from link {@code base} to link
     * {@code tip}. Fixed joints fold into the neighbouring transforms; revolute, continuous and
     * prismatic joints move about their normalised axes; names, limits and mimics are kept;
     * the robot is named after {@code <robot name>}. Only the {@code <link>} and
     * {@code <joint>} children of {@code <robot>} are read, and a DOCTYPE declaration is
     * refused, so no external entity is ever resolved.
     *
     * @param text   URDF text
     * @param base   the base link; null or empty for the only root
     * @param tip    the tip link; null or empty for the only leaf below {@code base}
     * @param source what to call the text in messages, or null for {@code <urdf>}
     * @return the robot along the chain
     * @throws DiffkinException {@code xml_syntax} (with the line), {@code urdf_cycle},
     *                          {@code urdf_two_parents}, {@code urdf_missing_link},
     *                          {@code duplicate_name}, {@code not_in_chain} (listing the
     *                          candidate links), {@code unsupported_joint}, {@code zero_axis},
     *                          {@code bad_mimic}, {@code bad_limits}, {@code empty_chain},
     *                          {@code missing_field}, and {@code wrong_type},
     *                          {@code wrong_shape} or {@code non_finite} for bad numbers
     */
    public static Robot loadUrdf(String text, String base, String tip, String source) {
        return Urdf.read(text, base, tip, source);
    }

    /**
     * The folder that replaces the built-in models of the jar: the system property
     * {@value #MODELS_DIR_PROPERTY}, else the environment variable {@value #MODELS_DIR_ENV}.
     *
     * @return the folder, or empty when neither names one and the models come from the jar
     */
    public static Optional<Path> modelsDir() {
        String dir = System.getProperty(MODELS_DIR_PROPERTY);
        if (!given(dir)) {
            dir = System.getenv(MODELS_DIR_ENV);
        }
        return given(dir) ? Optional.of(path(dir, null)) : Optional.empty();
    }

    /**
     * The names of the built-in models, sorted: the models inside the jar (the repository's
     * {@code models/}, listed in the resource {@code io/github/diffkin/models/index} when the
     * jar is built), or the {@code .json} files of {@link #modelsDir()} when one is set.
     *
     * @return the names, each of which loads with {@link #load(String)}
     * @throws DiffkinException {@code io_error} when the folder cannot be listed, or the jar
     *                          has no index
     */
    public static List<String> models() {
        Optional<Path> dir = modelsDir();
        if (dir.isEmpty()) {
            URL index = ModelLoader.class.getResource(MODELS_RESOURCE + "index");
            if (index == null) {
                throw new DiffkinException(
                        "io_error",
                        "the class path has no " + MODELS_RESOURCE.substring(1)
                                + "index: diffkin's jar is incomplete; set " + MODELS_DIR_PROPERTY + " or "
                                + MODELS_DIR_ENV);
            }
            return resourceText(index)
                    .lines()
                    .map(String::strip)
                    .filter(name -> !name.isEmpty())
                    .sorted()
                    .toList();
        }
        try (Stream<Path> files = Files.list(dir.get())) {
            return files.map(file -> file.getFileName().toString())
                    .filter(file -> file.endsWith(".json"))
                    .map(file -> file.substring(0, file.length() - ".json".length()))
                    .sorted()
                    .toList();
        } catch (IOException | UncheckedIOException e) {
            throw new DiffkinException("io_error", dir.get() + ": cannot list the built-in models: " + e);
        }
    }

    /**
     * The robot as a model in PoE space form with its base, tool, name, its chain joints'
     * names, limits and mimics, and its off-chain leaders as {@code poe.off_chain} when it has
     * any (section 8): {@code loadJson(toJson(robot), ...)} has the same {@code T(q)},
     * Jacobians, joint information and off-chain leaders.
     *
     * @param robot any robot
     * @return the model, pretty-printed JSON
     * @throws DiffkinException {@code bad_limits} for a joint (or an off-chain leader) with one
     *                          finite limit, which a model file cannot hold
     */
    public static String toJson(Robot robot) {
        ObjectNode model = JSON.createObjectNode();
        if (!robot.name().isEmpty()) {
            model.put("name", robot.name());
        }
        ObjectNode poe = model.putObject("poe").put("form", PoeForm.SPACE.id());
        ArrayNode screws = poe.putArray("screws");
        for (double[] screw : robot.screws(PoeForm.SPACE)) {
            ArrayNode row = screws.addArray();
            Arrays.stream(screw).forEach(row::add);
        }
        putMatrix(poe.putArray("M"), robot.home());
        ArrayNode joints = poe.putArray("joints");
        for (JointInfo j : robot.chainJointInfo()) {
            ObjectNode joint = joints.addObject().put("name", j.name());
            putLimits(joint, "joint " + Names.quote(j.name()), j.lower(), j.upper());
            if (j.mimic() != null) {
                joint.putObject("mimic")
                        .put("joint", robot.leaderName(j.mimic()))
                        .put("multiplier", j.mimic().multiplier())
                        .put("offset", j.mimic().offset());
            }
        }
        if (!robot.offChain().isEmpty()) {
            ArrayNode offChain = poe.putArray("off_chain");
            for (OffChainJoint j : robot.offChain()) {
                putLimits(
                        offChain.addObject()
                                .put("name", j.name())
                                .put("type", j.type().id()),
                        "off-chain leader " + Names.quote(j.name()),
                        j.lower(),
                        j.upper());
            }
        }
        putMatrix(model.putArray("base"), robot.base());
        putMatrix(model.putArray("tool"), robot.tool());
        return model.toPrettyString();
    }

    /**
     * The robot as URDF text (section 8): links {@code base_link}, {@code link1}, ...,
     * {@code tool0}, one per chain joint, with the joints' names (escaped, so that any name
     * reads back), limits and mimics, and each off-chain leader as a joint about z from
     * {@code base_link} to a link {@code off_chain1}, {@code off_chain2}, ..., which its
     * followers' {@code <mimic>} names; revolute joints with two finite limits are
     * {@code revolute}, others {@code continuous}; a prismatic joint's missing limit is
     * written as {@code 1e9} (or {@code -1e9}), and every {@code <limit>} has
     * {@code effort="1e9" velocity="1e9"}, the bound that stands for none.
     * {@code loadUrdf(toUrdf(robot), "base_link", "tool0", ...)} has the same {@code T(q)} and
     * Jacobians, base and tool folded into the chain, and the same joint variables and joint
     * information (off-chain leaders in the order of their first followers) but for a
     * prismatic joint without limits, which reads back limited to ±1e9 m.
     *
     * @param robot any robot without screw joints
     * @return the URDF text
     * @throws DiffkinException {@code unsupported_joint} for a screw joint, which URDF cannot describe
     */
    public static String toUrdf(Robot robot) {
        return Urdf.write(robot);
    }

    /**
     * Parses JSON strictly (spec/CONVENTIONS.md, section 8.1): one leading byte-order mark is
     * skipped; no NaN or Infinity tokens, no comments, nothing after the value, not empty; a
     * key given twice in one object, nesting deeper than {@link #MAX_DEPTH} and a lone
     * surrogate in a string are refused. Every number is read as the nearest double, so that
     * integers and decimals of any length and exponent read alike, an underflow is 0 and an
     * overflow is infinite (refused by {@link #number}, which quotes it as it was written).
     *
     * @throws DiffkinException {@code json_syntax}, with line and column
     */
    static JsonNode parse(String text, String source) {
        String body = text.startsWith("\uFEFF") ? text.substring(1) : text;
        try (JsonParser p = TOKENS.createParser(body)) {
            JsonToken first = p.nextToken();
            if (first == null) {
                throw new DiffkinException(
                        "json_syntax", Names.prefix(source) + "not well-formed JSON: the text is empty");
            }
            JsonNode node = value(p, first, 1, source);
            if (p.nextToken() != null) {
                throw syntax(source, p.currentTokenLocation(), "content after the end of the JSON value");
            }
            return node;
        } catch (JsonProcessingException e) {
            throw syntax(source, e.getLocation(), reason(e));
        } catch (IOException e) {
            throw new DiffkinException("json_syntax", Names.prefix(source) + "not well-formed JSON: " + e);
        }
    }

    /** The value that starts with token {@code t}, at nesting {@code depth} when it is an array or an object. */
    private static JsonNode value(JsonParser p, JsonToken t, int depth, String source) throws IOException {
        switch (t) {
            case START_OBJECT: {
                requireDepth(p, depth, source);
                ObjectNode object = JSON.createObjectNode();
                for (JsonToken k = p.nextToken(); k != JsonToken.END_OBJECT; k = p.nextToken()) {
                    String key = p.currentName();
                    requireUnicode(key, p, source);
                    if (object.has(key)) {
                        throw syntax(
                                source,
                                p.currentTokenLocation(),
                                "the key " + Names.quote(key) + " is given twice in one object");
                    }
                    object.set(key, value(p, p.nextToken(), depth + 1, source));
                }
                return object;
            }
            case START_ARRAY: {
                requireDepth(p, depth, source);
                ArrayNode array = JSON.createArrayNode();
                for (JsonToken e = p.nextToken(); e != JsonToken.END_ARRAY; e = p.nextToken()) {
                    array.add(value(p, e, depth + 1, source));
                }
                return array;
            }
            case VALUE_STRING: {
                String string = p.getText();
                requireUnicode(string, p, source);
                return TextNode.valueOf(string);
            }
            case VALUE_NUMBER_INT: {
                String digits = p.getText();
                if (digits.length() <= 18) {
                    long n = p.getLongValue();
                    return n == (int) n ? IntNode.valueOf((int) n) : LongNode.valueOf(n);
                }
                double x = Double.parseDouble(digits);
                return Double.isFinite(x) ? BigIntegerNode.valueOf(new BigInteger(digits)) : new Overflow(x, digits);
            }
            case VALUE_NUMBER_FLOAT: {
                String spelling = p.getText();
                double x = Double.parseDouble(spelling);
                return Double.isFinite(x) ? DoubleNode.valueOf(x) : new Overflow(x, spelling);
            }
            case VALUE_TRUE:
                return BooleanNode.TRUE;
            case VALUE_FALSE:
                return BooleanNode.FALSE;
            case VALUE_NULL:
                return NullNode.instance;
            default:
                throw syntax(source, p.currentTokenLocation(), "unexpected " + t);
        }
    }

    /** A JSON number beyond the double range: infinite, and quoted in messages as it was written. */
    private static final class Overflow extends DoubleNode {
        private static final long serialVersionUID = 1L;
        private final String spelling;

        Overflow(double value, String spelling) {
            super(value);
            this.spelling = spelling;
        }

        @Override
        public String asText() {
            return spelling;
        }
    }

    private static void requireDepth(JsonParser p, int depth, String source) {
        if (depth > MAX_DEPTH) {
            throw syntax(
                    source, p.currentTokenLocation(), "arrays and objects nested deeper than " + MAX_DEPTH + " levels");
        }
    }

    /** Refuses a string or key that holds a UTF-16 surrogate without its partner ({@code "\\ud800"}). */
    private static void requireUnicode(String s, JsonParser p, String source) {
        for (int i = 0; i < s.length(); i++) {
            char c = s.charAt(i);
            if (Character.isHighSurrogate(c) && i + 1 < s.length() && Character.isLowSurrogate(s.charAt(i + 1))) {
                i++;
            } else if (Character.isSurrogate(c)) {
                throw syntax(
                        source,
                        p.currentTokenLocation(),
                        "the string " + Names.quote(s) + " holds a lone surrogate, which is not Unicode text");
            }
        }
    }

    private static DiffkinException syntax(String source, JsonLocation at, String reason) {
        String where =
                at == null || at.getLineNr() < 1 ? "" : " at line " + at.getLineNr() + ", column " + at.getColumnNr();
        return new DiffkinException(
                "json_syntax", Names.prefix(source) + "not well-formed JSON" + where + ": " + reason);
    }

    /** Jackson's reason, without its advice to relax the parser, its source, or raw characters. */
    private static String reason(JsonProcessingException e) {
        String message = e.getOriginalMessage();
        int advice = message.indexOf(": enable `");
        String reason = advice < 0 ? message : message.substring(0, advice);
        return Names.ascii(
                reason.replace("[Source: REDACTED (`StreamReadFeature.INCLUDE_SOURCE_IN_LOCATION` disabled); ", "["));
    }

    /**
     * Bytes as UTF-8 text (spec/CONVENTIONS.md, section 8.1).
     *
     * @param source what to call them in messages
     * @param code   the code of bytes that are not UTF-8: {@code json_syntax} or {@code xml_syntax}
     * @throws DiffkinException {@code code}, naming the offset and the value of the first bad byte
     */
    static String utf8(byte[] bytes, String source, String code) {
        CharsetDecoder decoder = StandardCharsets.UTF_8
                .newDecoder()
                .onMalformedInput(CodingErrorAction.REPORT)
                .onUnmappableCharacter(CodingErrorAction.REPORT);
        ByteBuffer in = ByteBuffer.wrap(bytes);
        CharBuffer out = CharBuffer.allocate(bytes.length);
        CoderResult result = decoder.decode(in, out, true);
        if (!result.isError()) {
            result = decoder.flush(out);
        }
        if (result.isError()) {
            throw new DiffkinException(
                    code,
                    Names.prefix(source) + "not UTF-8 text: byte " + in.position() + " is 0x"
                            + String.format("%02x", bytes[in.position()] & 0xff));
        }
        return out.flip().toString();
    }

    /** Reads a model object found at {@code where}; a relative URDF path resolves against {@code baseDir}. */
    static Robot fromTree(JsonNode model, Where where, Path baseDir) {
        requireObject(model, where, MODEL_FIELDS);
        optionalText(model, "name", where);
        optionalText(model, "source", where);
        double angleScale = angleScale(model, where);
        JsonNode dh = model.get("dh"), poe = model.get("poe"), urdf = model.get("urdf");
        int forms = (dh == null ? 0 : 1) + (poe == null ? 0 : 1) + (urdf == null ? 0 : 1);
        if (forms != 1) {
            throw where.error(
                    "model_form",
                    "expected exactly one of \"dh\", \"poe\" and \"urdf\", got "
                            + (forms == 0 ? "none" : forms + " of them"));
        }
        double[] base = optionalMatrix4(model, "base", where);
        double[] tool = optionalMatrix4(model, "tool", where);
        Robot robot = dh != null
                ? dh(dh, where, angleScale, base, tool)
                : poe != null ? poe(poe, where, angleScale, base, tool) : urdf(urdf, where, baseDir, base, tool);
        return model.has("name") ? robot.withName(model.get("name").textValue()) : robot;
    }

    private static Robot dh(JsonNode dh, Where where, double angleScale, double[] base, double[] tool) {
        Where at = where.at("dh");
        requireObject(dh, at, DH_FIELDS);
        DHConvention convention = Names.choice(
                DHConvention.values(),
                text(field(dh, "convention", at), at.at("convention")),
                "unknown_convention",
                at.at("convention"));
        JsonNode rows = field(dh, "joints", at);
        List<DHJoint> joints = joints(rows, at.at("joints"), angleScale);
        List<OffChainJoint> offChain = offChain(dh, at, angleScale);
        return withJointFields(
                Dh.compile(joints, convention, base, tool, at, where),
                rows,
                at.at("joints"),
                offChain,
                at.at("off_chain"),
                angleScale);
    }

    private static Robot poe(JsonNode poe, Where where, double angleScale, double[] base, double[] tool) {
        Where at = where.at("poe");
        requireObject(poe, at, POE_FIELDS);
        PoeForm form = Names.choice(
                PoeForm.values(), text(field(poe, "form", at), at.at("form")), "unknown_form", at.at("form"));
        double[][] screws = screws(field(poe, "screws", at), at.at("screws"));
        double[] M = matrix4(field(poe, "M", at), at.at("M"));
        Robot robot = Poe.compile(screws, M, form, base, tool, at, where);
        JsonNode joints = poe.get("joints");
        List<OffChainJoint> offChain = offChain(poe, at, angleScale);
        Where wj = at.at("joints");
        if (joints == null) {
            joints = JSON.createArrayNode();
            for (int i = 0; i < screws.length; i++) {
                ((ArrayNode) joints).addObject();
            }
        }
        requireArray(joints, wj);
        if (joints.size() != screws.length) {
            throw wj.error(
                    "wrong_shape", "expected " + screws.length + " entries, one per screw, got " + joints.size());
        }
        for (int i = 0; i < joints.size(); i++) {
            requireObject(joints.get(i), wj.index(i), POE_JOINT_FIELDS);
        }
        return withJointFields(robot, joints, wj, offChain, at.at("off_chain"), angleScale);
    }

    private static Robot urdf(JsonNode urdf, Where where, Path baseDir, double[] base, double[] tool) {
        Where at = where.at("urdf");
        requireObject(urdf, at, URDF_FIELDS);
        Path file = path(text(field(urdf, "path", at), at.at("path")), baseDir);
        String link0 = urdf.has("base") ? text(urdf.get("base"), at.at("base")) : null;
        String link1 = urdf.has("tip") ? text(urdf.get("tip"), at.at("tip")) : null;
        String text;
        try {
            text = read(file, "xml_syntax");
        } catch (DiffkinException e) {
            throw at.at("path").error(e.code(), e.getMessage());
        }
        return Urdf.read(text, link0, link1, Names.prefix(where.source()) + file)
                .withBaseTool(base, tool);
    }

    /**
     * The off-chain leaders of {@code off_chain} in {@code dh} or {@code poe} at {@code where}
     * (section 8), none when it is absent; revolute limits in the file's angle unit.
     */
    private static List<OffChainJoint> offChain(JsonNode form, Where where, double angleScale) {
        JsonNode node = form.get("off_chain");
        if (node == null) {
            return List.of();
        }
        Where list = where.at("off_chain");
        requireArray(node, list);
        List<OffChainJoint> offChain = new ArrayList<>();
        for (int l = 0; l < node.size(); l++) {
            JsonNode j = node.get(l);
            Where at = list.index(l);
            requireObject(j, at, OFF_CHAIN_FIELDS);
            String name = text(field(j, "name", at), at.at("name"));
            JointType type = jointType(j, at);
            double scale = type == JointType.PRISMATIC ? 1 : angleScale;
            double[] limits = j.has("limits")
                    ? vector(j.get("limits"), at.at("limits"), 2)
                    : new double[] {Double.NEGATIVE_INFINITY, Double.POSITIVE_INFINITY};
            offChain.add(new OffChainJoint(name, type, scale * limits[0], scale * limits[1]));
        }
        return offChain;
    }

    /**
     * Names, limits and mimics from one object per chain joint (DH rows or
     * {@code poe.joints}, at {@code where}), with the off-chain leaders of {@code off_chain}
     * (at {@code offChainWhere}); revolute limits and offsets in the file's angle unit. The
     * names are checked before a mimic's leader is looked up among them.
     */
    private static Robot withJointFields(
            Robot robot,
            JsonNode rows,
            Where where,
            List<OffChainJoint> offChain,
            Where offChainWhere,
            double angleScale) {
        JointInfo[] info = new JointInfo[rows.size()];
        for (int i = 0; i < info.length; i++) {
            JsonNode row = rows.get(i);
            Where at = where.index(i);
            double scale = robot.chainJointType(i) == JointType.PRISMATIC ? 1 : angleScale;
            String name = row.has("name") ? text(row.get("name"), at.at("name")) : null;
            double[] limits = row.has("limits")
                    ? vector(row.get("limits"), at.at("limits"), 2)
                    : new double[] {Double.NEGATIVE_INFINITY, Double.POSITIVE_INFINITY};
            info[i] = new JointInfo(name, scale * limits[0], scale * limits[1], null);
        }
        String prefix = where + ": ", offChainPrefix = offChainWhere + ": ";
        robot.checkNames(List.of(info), offChain, prefix, offChainPrefix);
        for (int i = 0; i < info.length; i++) {
            if (rows.get(i).has("mimic")) {
                double scale = robot.chainJointType(i) == JointType.PRISMATIC ? 1 : angleScale;
                Mimic mimic = mimic(rows.get(i).get("mimic"), where.index(i).at("mimic"), info, offChain, scale);
                info[i] = new JointInfo(info[i].name(), info[i].lower(), info[i].upper(), mimic);
            }
        }
        return robot.withJointInfo(List.of(info), offChain, prefix, offChainPrefix);
    }

    /**
     * A mimic object; its leader is the chain joint named so in the file, or the off-chain
     * leader of that name.
     */
    private static Mimic mimic(JsonNode node, Where at, JointInfo[] info, List<OffChainJoint> offChain, double scale) {
        requireObject(node, at, MIMIC_FIELDS);
        String leader = text(field(node, "joint", at), at.at("joint"));
        int chain = Arrays.stream(info).map(JointInfo::name).toList().indexOf(leader);
        int off = offChain.stream().map(OffChainJoint::name).toList().indexOf(leader);
        if (chain < 0 && off < 0) {
            throw at.at("joint")
                    .error(
                            "bad_mimic",
                            "no joint is named " + Names.quote(leader) + ", neither on the chain nor in off_chain");
        }
        double multiplier = node.has("multiplier") ? number(node.get("multiplier"), at.at("multiplier")) : 1;
        double offset = node.has("offset") ? scale * number(node.get("offset"), at.at("offset")) : 0;
        return chain >= 0 ? new Mimic(chain, multiplier, offset) : Mimic.offChain(off, multiplier, offset);
    }

    /**
     * The whole text of a model file or URDF (spec/CONVENTIONS.md, section 8.1): a regular
     * file, after following links, of at most {@link #MAX_FILE_BYTES}, in UTF-8.
     *
     * @param code the code of a file that is not UTF-8: {@code json_syntax} or {@code xml_syntax}
     * @throws DiffkinException {@code io_error} naming the path and what it is, or {@code code}
     */
    private static String read(Path path, String code) {
        BasicFileAttributes attributes;
        try {
            attributes = Files.readAttributes(path, BasicFileAttributes.class);
        } catch (IOException | RuntimeException e) {
            throw new DiffkinException("io_error", path + ": cannot read the file: " + e);
        }
        if (!attributes.isRegularFile()) {
            throw new DiffkinException("io_error", path + ": expected a regular file, got " + kind(path, attributes));
        }
        if (attributes.size() > MAX_FILE_BYTES) {
            throw tooLarge(path, attributes.size() + " bytes");
        }
        byte[] bytes;
        try (InputStream in = Files.newInputStream(path)) {
            bytes = in.readNBytes((int) MAX_FILE_BYTES + 1);
        } catch (IOException | RuntimeException e) {
            throw new DiffkinException("io_error", path + ": cannot read the file: " + e);
        }
        if (bytes.length > MAX_FILE_BYTES) {
            throw tooLarge(path, "more than that");
        }
        return utf8(bytes, path.toString(), code);
    }

    private static DiffkinException tooLarge(Path path, String size) {
        return new DiffkinException(
                "io_error", path + ": expected a file of at most " + (MAX_FILE_BYTES >> 20) + " MiB, got " + size);
    }

    /** What a path that is not a regular file is, for messages. */
    private static String kind(Path path, BasicFileAttributes attributes) {
        if (attributes.isDirectory()) {
            return "a directory";
        }
        try {
            switch ((Integer) Files.getAttribute(path, "unix:mode") & 0170000) {
                case 0010000:
                    return "a FIFO";
                case 0020000:
                    return "a character device";
                case 0060000:
                    return "a block device";
                case 0140000:
                    return "a socket";
                default:
                    return "a special file";
            }
        } catch (IOException | RuntimeException e) {
            return "a special file";
        }
    }

    /** {@code text} as a path, against {@code dir} when it is relative and {@code dir} is not null. */
    private static Path path(String text, Path dir) {
        try {
            return dir == null ? Path.of(text) : dir.resolve(text);
        } catch (InvalidPathException e) {
            throw new DiffkinException("io_error", text + ": not a file path: " + e.getMessage());
        }
    }

    private static boolean given(String s) {
        return s != null && !s.isEmpty();
    }

    /** The whole text of a UTF-8 resource of the jar. */
    private static String resourceText(URL resource) {
        try (InputStream in = resource.openStream()) {
            return new String(in.readAllBytes(), StandardCharsets.UTF_8);
        } catch (IOException e) {
            throw new DiffkinException("io_error", resource + ": cannot read the resource: " + e);
        }
    }

    /** {@code "limits": [lower, upper]} when both are finite, nothing when neither is. */
    private static void putLimits(ObjectNode joint, String what, double lower, double upper) {
        if (Double.isFinite(lower) || Double.isFinite(upper)) {
            if (!Double.isFinite(lower) || !Double.isFinite(upper)) {
                throw new DiffkinException(
                        "bad_limits",
                        what + ": a model file holds two finite limits or none, got [" + lower + ", " + upper + "]");
            }
            joint.putArray("limits").add(lower).add(upper);
        }
    }

    private static void putMatrix(ArrayNode rows, double[] T) {
        for (int i = 0; i < 4; i++) {
            rows.addArray().add(T[4 * i]).add(T[4 * i + 1]).add(T[4 * i + 2]).add(T[4 * i + 3]);
        }
    }

    private static double angleScale(JsonNode model, Where where) {
        JsonNode unit = model.get("angle_unit");
        if (unit == null) {
            return 1;
        }
        Where at = where.at("angle_unit");
        String id = text(unit, at);
        if (id.equals("rad")) {
            return 1;
        }
        if (id.equals("deg")) {
            return Math.PI / 180;
        }
        throw at.error("unknown_angle_unit", "expected \"rad\" or \"deg\", got " + Names.quote(id));
    }

    /** The "type" field of a DH row or an off-chain leader: revolute or prismatic. */
    private static JointType jointType(JsonNode j, Where at) {
        return Names.choice(
                DH_JOINT_TYPES, text(field(j, "type", at), at.at("type")), "unknown_joint_type", at.at("type"));
    }

    private static List<DHJoint> joints(JsonNode node, Where where, double angleScale) {
        requireArray(node, where);
        List<DHJoint> joints = new ArrayList<>();
        for (int i = 0; i < node.size(); i++) {
            JsonNode j = node.get(i);
            Where at = where.index(i);
            requireObject(j, at, JOINT_FIELDS);
            JointType type = jointType(j, at);
            joints.add(new DHJoint(
                    type,
                    number(field(j, "a", at), at.at("a")),
                    number(field(j, "alpha", at), at.at("alpha")) * angleScale,
                    number(field(j, "d", at), at.at("d")),
                    number(field(j, "theta", at), at.at("theta")) * angleScale));
        }
        return joints;
    }

    private static double[][] screws(JsonNode node, Where where) {
        requireArray(node, where);
        double[][] screws = new double[node.size()][];
        for (int i = 0; i < screws.length; i++) {
            screws[i] = vector(node.get(i), where.index(i), 6);
        }
        return screws;
    }

    private static double[] optionalMatrix4(JsonNode model, String name, Where where) {
        JsonNode node = model.get(name);
        return node == null ? null : matrix4(node, where.at(name));
    }

    /** A 4x4 matrix as a list of 4 rows of 4 numbers, to row-major {@code double[16]}. */
    static double[] matrix4(JsonNode node, Where where) {
        requireArray(node, where);
        if (node.size() != 4) {
            throw where.error("wrong_shape", "expected a 4x4 matrix (4 rows), got " + node.size() + " rows");
        }
        double[] T = new double[16];
        for (int i = 0; i < 4; i++) {
            System.arraycopy(vector(node.get(i), where.index(i), 4), 0, T, 4 * i, 4);
        }
        return T;
    }

    /** An array of exactly {@code length} finite numbers. */
    static double[] vector(JsonNode node, Where where, int length) {
        requireArray(node, where);
        if (node.size() != length) {
            throw where.error("wrong_shape", "expected " + length + " numbers, got " + node.size());
        }
        double[] v = new double[length];
        for (int i = 0; i < length; i++) {
            v[i] = number(node.get(i), where.index(i));
        }
        return v;
    }

    /** A finite JSON number. */
    static double number(JsonNode node, Where where) {
        if (!node.isNumber()) {
            throw where.error("wrong_type", "expected a number, got " + kind(node));
        }
        double x = node.doubleValue();
        if (!Double.isFinite(x)) {
            String text = node.asText();
            throw where.error(
                    "non_finite",
                    "expected a finite number, got "
                            + (text.length() > 40 ? text.substring(0, 20) + "... (" + text.length() + " digits)" : text)
                            + ", which overflows a double");
        }
        return x;
    }

    private static String text(JsonNode node, Where where) {
        if (!node.isTextual()) {
            throw where.error("wrong_type", "expected a string, got " + kind(node));
        }
        return node.textValue();
    }

    private static void optionalText(JsonNode model, String name, Where where) {
        JsonNode node = model.get(name);
        if (node != null) {
            text(node, where.at(name));
        }
    }

    /** The required field {@code name} of an object. */
    static JsonNode field(JsonNode object, String name, Where where) {
        JsonNode node = object.get(name);
        if (node == null) {
            throw where.error("missing_field", "expected a field " + Names.quote(name) + ", got none");
        }
        return node;
    }

    /** An object whose fields are all in {@code allowed}. */
    static void requireObject(JsonNode node, Where where, Set<String> allowed) {
        if (!node.isObject()) {
            throw where.error("wrong_type", "expected an object, got " + kind(node));
        }
        for (Iterator<String> names = node.fieldNames(); names.hasNext(); ) {
            String name = names.next();
            if (!allowed.contains(name)) {
                throw where.error(
                        "unknown_field",
                        "unknown field " + Names.quote(name) + "; expected only "
                                + String.join(", ", allowed.stream().sorted().toList()));
            }
        }
    }

    static void requireArray(JsonNode node, Where where) {
        if (!node.isArray()) {
            throw where.error("wrong_type", "expected an array, got " + kind(node));
        }
    }

    /** The JSON type of a node, for messages. */
    static String kind(JsonNode node) {
        switch (node.getNodeType()) {
            case ARRAY:
                return "an array";
            case OBJECT:
                return "an object";
            case STRING:
                return "a string " + Names.quote(node.textValue());
            case NUMBER:
                return "a number " + node.asText();
            case BOOLEAN:
                return "a boolean " + node.asText();
            case NULL:
                return "null";
            default:
                return node.getNodeType().toString().toLowerCase();
        }
    }
}
