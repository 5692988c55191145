function spec = readUrdf(text, base, tip, source)
    % READURDF  The chain of a URDF between two links (spec/CONVENTIONS.md section 6.4).
    %
    %   spec = diffkin.internal.readUrdf(text, base, tip, source); base and tip: link names,
    %   '' for the root and the only leaf; source names the text in messages. Octave has no XML
    %   reader, so the URDF is parsed by the C++ library (cpp/include/diffkin/urdf.hpp) in the
    %   compiled file diffkin_mex, which returns the chain's fixed transforms, link offsets,
    %   joint types, names, limits and mimics, its off-chain leaders (section 6.5: a follower's
    %   leader off the chain, a revolute, continuous or prismatic joint of the file that is
    %   no mimic, with its type and limits; a mimic's leader index n + j names the j-th), its
    %   link names and its named frames (section 6.7).
    %
    %   Errors: diffkin:io_error without the compiled file, and the URDF codes of section 9
    %   (xml_syntax, urdf_cycle, not_in_chain, bad_mimic, ...) from the C++ reader.

    if ~diffkin.internal.compiled()
        message = ['%s: reading URDF needs the compiled file diffkin_mex, which is not on the ', ...
                   'path: build it with "scripts/setup octave" (into build/octave), or see ', ...
                   'docs/getting-started/matlab.md'];
        diffkin.internal.raise('io_error', sprintf(message, source));
    end
    chain = diffkin.internal.callMex('urdf', text, base, tip, source);
    n = numel(chain.types);
    spec = diffkin.internal.newSpec(chain.F, chain.L, chain.types, chain.pitch, eye(4), eye(4));
    spec.name = chain.name;
    spec.linkNames = chain.link_names;
    spec.namedFrames = struct('name', cell(1, 0), 'link', [], 'T_link_frame', []);
    if ~isempty(chain.named_frames)
        spec.namedFrames = reshape(chain.named_frames, 1, []);
    end
    for i = 1:n
        spec.joints(i) = struct('name', chain.names{i}, 'lower', chain.lower(i), ...
                                'upper', chain.upper(i), 'leader', chain.leader(i), ...
                                'multiplier', chain.multiplier(i), 'offset', chain.offset(i));
    end
    if ~isempty(chain.off_chain)
        spec.offChain = reshape(chain.off_chain, 1, []);
    end
end
