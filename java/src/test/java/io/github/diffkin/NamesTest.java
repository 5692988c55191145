package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertDoesNotThrow;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;
import static org.junit.jupiter.api.Assertions.fail;

import com.fasterxml.jackson.core.JsonPointer;
import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import com.fasterxml.jackson.databind.node.ArrayNode;
import com.fasterxml.jackson.databind.node.ObjectNode;
import java.io.IOException;
import java.lang.reflect.InvocationTargetException;
import java.lang.reflect.Method;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import java.util.Set;
import java.util.TreeMap;
import java.util.TreeSet;
import java.util.regex.Matcher;
import java.util.regex.Pattern;
import java.util.stream.Stream;
import org.junit.jupiter.api.Test;

/**
 * spec/names.json, the one table of the ids of diffkin's enumerations and of its error codes,
 * against the Java library: every enum of the sources is an enumeration of the table with its
 * ids, both ways, and {@code of} takes each id and refuses another name with the table's code;
 * the model reader takes every id of a model field; the codes that the sources give a
 * {@link DiffkinException} (or a method that throws one with a code it is given) are those the
 * table lists for Java.
 */
class NamesTest {
    private static final ObjectMapper JSON = new ObjectMapper();
    private static final Path SOURCES = Fixtures.repo().resolve("java/src/main/java");

    private static JsonNode table() throws IOException {
        return JSON.readTree(Fixtures.repo().resolve("spec/names.json").toFile());
    }

    private static List<String> ids(JsonNode enumeration) {
        List<String> out = new ArrayList<>();
        enumeration.get("ids").forEach(entry -> out.add(entry.get("id").asText()));
        return out;
    }

    private static boolean flagged(JsonNode enumeration, String id, String flag) {
        for (JsonNode entry : enumeration.get("ids")) {
            if (entry.get("id").asText().equals(id) && entry.has("flags")) {
                for (JsonNode f : entry.get("flags")) {
                    if (f.asText().equals(flag)) {
                        return true;
                    }
                }
            }
        }
        return false;
    }

    /** A name that is no id of the enumeration (every id joined: longer than each), as in the other languages. */
    private static String bogus(JsonNode enumeration) {
        return String.join("_", ids(enumeration)) + "_x";
    }

    private static String difference(Set<String> inJava, Set<String> inTable) {
        Set<String> extra = new TreeSet<>(inJava);
        extra.removeAll(inTable);
        Set<String> missing = new TreeSet<>(inTable);
        missing.removeAll(inJava);
        return extra.isEmpty() && missing.isEmpty()
                ? ""
                : "not in spec/names.json: " + extra + "; in spec/names.json, not in Java: " + missing;
    }

    /** Each source file's text with comments blanked (string literals kept), by its path. */
    private static Map<Path, String> sources() throws IOException {
        Map<Path, String> out = new TreeMap<>();
        try (Stream<Path> files = Files.walk(SOURCES)) {
            for (Path path : (Iterable<Path>) files.filter(p -> p.toString().endsWith(".java"))::iterator) {
                out.put(path, withoutComments(Files.readString(path)));
            }
        }
        assertTrue(out.size() > 10, "the Java sources are no longer found under " + SOURCES);
        return out;
    }

    private static String withoutComments(String text) {
        StringBuilder out = new StringBuilder(text.length());
        int n = text.length();
        for (int i = 0; i < n; i++) {
            char c = text.charAt(i);
            if (c == '"' || c == '\'') {
                int j = i + 1;
                while (j < n && text.charAt(j) != c) {
                    j += text.charAt(j) == '\\' ? 2 : 1;
                }
                out.append(text, i, Math.min(j + 1, n));
                i = j;
            } else if (text.startsWith("//", i) || text.startsWith("/*", i)) {
                int end = text.startsWith("//", i) ? text.indexOf('\n', i) : text.indexOf("*/", i + 2) + 2;
                end = end < i ? n : end;
                for (int k = i; k < end; k++) {
                    out.append(text.charAt(k) == '\n' ? '\n' : ' ');
                }
                i = end - 1;
            } else {
                out.append(c);
            }
        }
        return out.toString();
    }

    private static int lineOf(String text, int offset) {
        return (int) text.substring(0, offset).chars().filter(ch -> ch == '\n').count() + 1;
    }

    /** The top-level arguments of the call whose "(" is at {@code start}. */
    private static List<String> arguments(String text, int start) {
        List<String> args = new ArrayList<>();
        StringBuilder current = new StringBuilder();
        int depth = 0;
        for (int i = start; i < text.length(); i++) {
            char c = text.charAt(i);
            if (c == '"' || c == '\'') {
                int j = i + 1;
                while (text.charAt(j) != c) {
                    j += text.charAt(j) == '\\' ? 2 : 1;
                }
                current.append(text, i, j + 1);
                i = j;
                continue;
            }
            if (c == '(' || c == '[' || c == '{') {
                depth++;
                if (depth == 1) {
                    continue;
                }
            } else if (c == ')' || c == ']' || c == '}') {
                depth--;
                if (depth == 0) {
                    args.add(current.toString().trim());
                    return args;
                }
            } else if (c == ',' && depth == 1) {
                args.add(current.toString().trim());
                current.setLength(0);
                continue;
            }
            current.append(c);
        }
        throw new AssertionError("no ) closes the call at offset " + start);
    }

    /** The binary name of each enum of the sources: a top-level one, or one inside its file's class. */
    private static Map<String, String> enumsOfTheSources() throws IOException {
        Map<String, String> out = new TreeMap<>();
        Pattern declaration = Pattern.compile("\\benum\\s+(\\w+)([^{]*)\\{");
        for (Map.Entry<Path, String> source : sources().entrySet()) {
            String outer = source.getKey().getFileName().toString().replace(".java", "");
            Matcher m = declaration.matcher(source.getValue());
            while (m.find()) {
                String name = m.group(1).equals(outer) ? outer : outer + "$" + m.group(1);
                String where = source.getKey().getFileName() + ":" + lineOf(source.getValue(), m.start());
                assertTrue(m.group(2).contains("Names.Named"), where + ": the enum " + name + " is not Names.Named");
                out.put("io.github.diffkin." + name, where);
            }
        }
        return out;
    }

    @Test
    void everyEnumOfTheSourcesIsAnEnumerationOfTheTableWithItsIds() throws Exception {
        Map<String, String> declared = enumsOfTheSources();
        Map<String, JsonNode> listed = new TreeMap<>();
        List<String> problems = new ArrayList<>();
        table().get("enums").properties().forEach(e -> {
            boolean inJava = false;
            for (JsonNode language : e.getValue().get("languages")) {
                inJava |= language.asText().equals("java");
            }
            if (inJava
                    && !e.getValue().get("types").has("java")
                    && !e.getValue().has("model_field")) {
                problems.add(e.getKey() + ": taken by Java, with neither a type nor a model field to check");
            }
            JsonNode java = e.getValue().get("types").get("java");
            if (java != null) {
                String type = java.asText();
                int last = type.lastIndexOf('.');
                boolean nested = Character.isUpperCase(type.charAt(type.lastIndexOf('.', last - 1) + 1));
                listed.put(nested ? type.substring(0, last) + "$" + type.substring(last + 1) : type, e.getValue());
            }
        });
        String enums = difference(declared.keySet(), listed.keySet());
        if (!enums.isEmpty()) {
            problems.add("the enums of the Java sources: " + enums);
        }
        for (Map.Entry<String, JsonNode> entry : listed.entrySet()) {
            if (!declared.containsKey(entry.getKey())) {
                continue;
            }
            String where = entry.getKey() + " (" + declared.get(entry.getKey()) + ")";
            Class<?> type = Class.forName(entry.getKey());
            JsonNode enumeration = entry.getValue();
            List<String> inJava = new ArrayList<>();
            for (Object constant : type.getEnumConstants()) {
                inJava.add(((Names.Named) constant).id());
            }
            String ids = difference(new TreeSet<>(inJava), new TreeSet<>(ids(enumeration)));
            if (!ids.isEmpty() || inJava.size() != new TreeSet<>(inJava).size()) {
                problems.add(where + ": " + (ids.isEmpty() ? "an id twice: " + inJava : ids));
            }
            Method of;
            try {
                of = type.getMethod("of", String.class);
            } catch (NoSuchMethodException e) {
                continue; // an enumeration that Java only reports (JointType)
            }
            for (String id : ids(enumeration)) {
                try {
                    Object value = of.invoke(null, id);
                    if (!((Names.Named) value).id().equals(id)) {
                        problems.add(where + ": of(\"" + id + "\") is " + value);
                    }
                } catch (InvocationTargetException e) {
                    problems.add(where + ": of(\"" + id + "\") throws " + e.getCause());
                }
            }
            try {
                problems.add(where + ": of(\"" + bogus(enumeration) + "\") is " + of.invoke(null, bogus(enumeration)));
            } catch (InvocationTargetException e) {
                String code = ((DiffkinException) e.getCause()).code();
                if (!code.equals(enumeration.get("code").asText())) {
                    problems.add(where + ": of refuses a name with " + code + ", spec/names.json says "
                            + enumeration.get("code").asText());
                }
            }
        }
        if (!problems.isEmpty()) {
            fail(String.join("\n", problems));
        }
    }

    private static final String DH = "{\"dh\": {\"convention\": \"standard\", \"joints\": "
            + "[{\"type\": \"revolute\", \"a\": 0.5, \"alpha\": 0, \"d\": 0, \"theta\": 0}]}}";
    private static final String POE = "{\"poe\": {\"form\": \"space\", \"screws\": [[0, 0, 1, 0, 0, 0]], "
            + "\"M\": [[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}}";

    /** The smallest model that the field fits into, with the field set to {@code id}. */
    private static String modelWith(String field, String id) throws IOException {
        ObjectNode model = (ObjectNode) JSON.readTree(field.startsWith("/poe/") ? POE : DH);
        JsonPointer pointer = JsonPointer.compile(field);
        JsonNode parent = model.at(pointer.head());
        if (parent instanceof ArrayNode) {
            ((ArrayNode) parent).set(pointer.last().getMatchingIndex(), id);
        } else {
            ((ObjectNode) parent).put(pointer.last().getMatchingProperty(), id);
        }
        return JSON.writeValueAsString(model);
    }

    @Test
    void theModelReaderTakesTheIdsOfEveryModelField() throws IOException {
        int fields = 0;
        for (Map.Entry<String, JsonNode> e : table().get("enums").properties()) {
            JsonNode enumeration = e.getValue();
            if (!enumeration.has("model_field")) {
                continue;
            }
            fields++;
            String field = enumeration.get("model_field").asText();
            List<String> refused = new ArrayList<>(List.of(bogus(enumeration)));
            for (String id : ids(enumeration)) {
                if (flagged(enumeration, id, "reported_only")) {
                    refused.add(id);
                } else {
                    String model = modelWith(field, id);
                    assertDoesNotThrow(() -> ModelLoader.loadJson(model, "model.json"), e.getKey() + " " + id);
                }
            }
            for (String id : refused) {
                String model = modelWith(field, id);
                DiffkinException error = assertThrows(
                        DiffkinException.class, () -> ModelLoader.loadJson(model, "m"), e.getKey() + " " + id);
                assertEquals(enumeration.get("code").asText(), error.code(), error.getMessage());
            }
        }
        assertTrue(fields >= 4, "model fields of spec/names.json: " + fields);
    }

    @Test
    void theCodesTheSourcesRaiseAreThoseTheTableListsForJava() throws IOException {
        Map<Path, String> sources = sources();
        // The methods that take a code, and the position of that parameter.
        Map<String, Integer> takesCode = new HashMap<>();
        Pattern declaration =
                Pattern.compile("(\\w+)\\s*\\(([^()]*\\bString\\s+code\\b[^()]*)\\)\\s*(throws[\\w\\s,.]+)?\\{");
        for (String text : sources.values()) {
            Matcher m = declaration.matcher(text);
            while (m.find()) {
                String[] params = m.group(2).split(",");
                for (int i = 0; i < params.length; i++) {
                    if (params[i].trim().matches(".*\\bcode$")) {
                        takesCode.put(m.group(1), i);
                    }
                }
            }
        }
        assertTrue(takesCode.containsKey("DiffkinException"), "the constructor of DiffkinException: " + takesCode);
        Map<String, List<String>> found = new TreeMap<>();
        Pattern call = Pattern.compile("\\b(" + String.join("|", takesCode.keySet()) + ")\\s*\\(");
        Pattern literal = Pattern.compile("\"([a-z0-9_]+)\"");
        for (Map.Entry<Path, String> source : sources.entrySet()) {
            Matcher m = call.matcher(source.getValue());
            while (m.find()) {
                List<String> args = arguments(source.getValue(), m.end() - 1);
                int k = takesCode.get(m.group(1));
                Matcher code = k < args.size() ? literal.matcher(args.get(k)) : null;
                if (code != null && code.matches()) {
                    found.computeIfAbsent(code.group(1), x -> new ArrayList<>())
                            .add(source.getKey().getFileName() + ":" + lineOf(source.getValue(), m.start()));
                }
            }
        }
        Set<String> listed = new TreeSet<>();
        Set<String> known = new TreeSet<>();
        for (String list : new String[] {"error_codes", "other_codes"}) {
            for (JsonNode entry : table().get(list)) {
                known.add(entry.get("code").asText());
                entry.get("languages").forEach(l -> {
                    if (l.asText().equals("java")) {
                        listed.add(entry.get("code").asText());
                    }
                });
            }
        }
        List<String> problems = new ArrayList<>();
        for (Map.Entry<String, List<String>> f : found.entrySet()) {
            if (!listed.contains(f.getKey())) {
                problems.add("\"" + f.getKey() + "\" at " + f.getValue()
                        + (known.contains(f.getKey())
                                ? " is not listed for Java in spec/names.json"
                                : " is no code of spec/names.json"));
            }
        }
        for (String code : listed) {
            if (!found.containsKey(code)) {
                problems.add("spec/names.json lists \"" + code + "\" for Java, which the Java sources never raise");
            }
        }
        assertFalse(found.isEmpty(), "no code found in the Java sources");
        if (!problems.isEmpty()) {
            fail(String.join("\n", problems));
        }
    }
}
