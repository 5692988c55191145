package io.github.diffkin;

import com.fasterxml.jackson.core.JsonLocation;
import com.fasterxml.jackson.core.JsonProcessingException;
import com.fasterxml.jackson.core.StreamReadFeature;
import com.fasterxml.jackson.core.json.JsonReadFeature;
import com.fasterxml.jackson.databind.DeserializationFeature;
import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import com.fasterxml.jackson.databind.json.JsonMapper;
import java.io.IOException;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.Iterator;
import java.util.List;
import java.util.Set;

/**
 * The {@code io} module: reads model files (spec/CONVENTIONS.md, section 8) strictly, and
 * reports every problem with a code of section 9 and a message naming the source, the field
 * path (for example {@code dh.joints[2].alpha}), what was expected and what came.
 *
 * <p>With {@code "angle_unit": "deg"} the DH angles {@code alpha} and {@code theta} of the
 * file are converted to radians; joint values {@code q} are always radians.
 */
public final class ModelLoader {
    private static final ObjectMapper JSON = JsonMapper.builder()
            .disable(JsonReadFeature.ALLOW_NON_NUMERIC_NUMBERS)
            .enable(StreamReadFeature.STRICT_DUPLICATE_DETECTION)
            .enable(DeserializationFeature.FAIL_ON_TRAILING_TOKENS)
            .enable(DeserializationFeature.USE_BIG_DECIMAL_FOR_FLOATS)
            .build();

    private static final Set<String> MODEL_FIELDS =
            Set.of("name", "source", "angle_unit", "dh", "poe", "base", "tool");
    private static final Set<String> DH_FIELDS = Set.of("convention", "joints");
    private static final Set<String> JOINT_FIELDS = Set.of("type", "a", "alpha", "d", "theta");
    private static final Set<String> POE_FIELDS = Set.of("form", "screws", "M");
    private static final JointType[] DH_JOINT_TYPES = {JointType.REVOLUTE, JointType.PRISMATIC};

    private ModelLoader() {
    }

    /**
     * @param path a model file, UTF-8 JSON
     * @return the robot it describes
     * @throws DiffkinException {@code io_error} when it cannot be read, or any code of
     *                          section 9 for its content
     */
    public static Robot load(Path path) {
        String text;
        try {
            text = Files.readString(path, StandardCharsets.UTF_8);
        } catch (IOException | RuntimeException e) {
            throw new DiffkinException("io_error", path + ": cannot read the file: " + e);
        }
        return loadJson(text, path.toString());
    }

    /**
     * @param text   the JSON text of a model
     * @param source what to call it in messages (a file name), or null
     * @return the robot it describes
     * @throws DiffkinException a code of section 9
     */
    public static Robot loadJson(String text, String source) {
        return fromTree(parse(text, source), Where.root(source));
    }

    /**
     * Parses JSON strictly: no NaN or Infinity tokens, no duplicate keys, nothing after the
     * value, not empty. Decimals are kept exact until {@link #number} rounds them, so that an
     * overflowing number is reported as it was written.
     *
     * @throws DiffkinException {@code json_syntax}, with line and column
     */
    static JsonNode parse(String text, String source) {
        JsonNode node;
        try {
            node = JSON.readTree(text);
        } catch (JsonProcessingException e) {
            JsonLocation at = e.getLocation();
            String where = at == null ? "" : " at line " + at.getLineNr() + ", column " + at.getColumnNr();
            throw new DiffkinException("json_syntax",
                    Names.prefix(source) + "not well-formed JSON" + where + ": " + reason(e));
        }
        if (node == null || node.isMissingNode()) {
            throw new DiffkinException("json_syntax", Names.prefix(source) + "not well-formed JSON: the text is empty");
        }
        return node;
    }

    /** Jackson's reason, without its advice to relax the parser. */
    private static String reason(JsonProcessingException e) {
        String message = e.getOriginalMessage();
        if (message.startsWith("Trailing token")) {
            return "content after the end of the JSON value";
        }
        int advice = message.indexOf(": enable `");
        String reason = advice < 0 ? message : message.substring(0, advice);
        return reason.replace("[Source: REDACTED (`StreamReadFeature.INCLUDE_SOURCE_IN_LOCATION` disabled); ", "[");
    }

    /** Reads a model object found at {@code where}. */
    static Robot fromTree(JsonNode model, Where where) {
        requireObject(model, where, MODEL_FIELDS);
        optionalText(model, "name", where);
        optionalText(model, "source", where);
        double angleScale = angleScale(model, where);
        JsonNode dh = model.get("dh"), poe = model.get("poe");
        if ((dh == null) == (poe == null)) {
            throw where.error("model_form", "expected exactly one of \"dh\" and \"poe\", got "
                    + (dh == null ? "neither" : "both"));
        }
        double[] base = optionalMatrix4(model, "base", where);
        double[] tool = optionalMatrix4(model, "tool", where);
        if (dh != null) {
            Where at = where.at("dh");
            requireObject(dh, at, DH_FIELDS);
            DHConvention convention = Names.choice(DHConvention.values(),
                    text(field(dh, "convention", at), at.at("convention")),
                    "unknown_convention", at.at("convention").toString());
            List<DHJoint> joints = joints(field(dh, "joints", at), at.at("joints"), angleScale);
            return Dh.compile(joints, convention, base, tool, at, where);
        }
        Where at = where.at("poe");
        requireObject(poe, at, POE_FIELDS);
        PoeForm form = Names.choice(PoeForm.values(), text(field(poe, "form", at), at.at("form")),
                "unknown_form", at.at("form").toString());
        double[][] screws = screws(field(poe, "screws", at), at.at("screws"));
        double[] M = matrix4(field(poe, "M", at), at.at("M"));
        return Poe.compile(screws, M, form, base, tool, at, where);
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

    private static List<DHJoint> joints(JsonNode node, Where where, double angleScale) {
        requireArray(node, where);
        List<DHJoint> joints = new ArrayList<>();
        for (int i = 0; i < node.size(); i++) {
            JsonNode j = node.get(i);
            Where at = where.index(i);
            requireObject(j, at, JOINT_FIELDS);
            JointType type = Names.choice(DH_JOINT_TYPES, text(field(j, "type", at), at.at("type")),
                    "unknown_joint_type", at.at("type").toString());
            joints.add(new DHJoint(type,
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
            throw where.error("non_finite", "expected a finite number, got "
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
                throw where.error("unknown_field", "unknown field " + Names.quote(name)
                        + "; expected only " + String.join(", ", allowed.stream().sorted().toList()));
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
            case ARRAY: return "an array";
            case OBJECT: return "an object";
            case STRING: return "a string " + Names.quote(node.textValue());
            case NUMBER: return "a number " + node.asText();
            case BOOLEAN: return "a boolean " + node.asText();
            case NULL: return "null";
            default: return node.getNodeType().toString().toLowerCase();
        }
    }
}
