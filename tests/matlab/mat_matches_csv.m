function mat_matches_csv(dir)
  % Every trace-*.csv of an `adrcsm run --format csv,mat` folder against its .mat: each
  % column equal bit for bit, the metrics struct equal to metrics.json's metrics (NaN where
  % JSON has null) to one unit in the last place (Octave's jsondecode is not correctly
  % rounded: it reads 40902.882257758596 as the double below it), the scenario's name.
  % Errors (Octave's exit status 1) on a difference.
  files = dir_list(dir, 'trace-*.csv');
  if isempty(files)
    error('mat_matches_csv: no trace CSV in %s', dir);
  end
  info = jsondecode(fileread(fullfile(dir, 'metrics.json')));
  for k = 1:numel(files)
    csv_file = fullfile(dir, files{k});
    mat_file = [csv_file(1:end-4) '.mat'];
    header = strsplit(strtrim(fgetl_first(csv_file)), ',');
    values = dlmread(csv_file, ',', 1, 0);
    m = load(mat_file);
    for c = 1:numel(header)
      name = header{c};
      if !isfield(m, name)
        error('%s: no variable %s', mat_file, name);
      end
      a = m.(name);
      b = values(:, c);
      if !isequal(size(a), size(b)) || any(typecast(a, 'uint64') != typecast(b, 'uint64'))
        error('%s: column %s differs from the CSV', mat_file, name);
      end
    end
    if !strcmp(m.scenario, info.scenario)
      error('%s: scenario %s, metrics.json says %s', mat_file, m.scenario, info.scenario);
    end
    expected = json_metrics(info, m.controller);
    fields = fieldnames(expected);
    if !isequal(sort(fieldnames(m.metrics)), sort(fields))
      error('%s: the metrics fields differ from metrics.json''s', mat_file);
    end
    for f = 1:numel(fields)
      j = expected.(fields{f});
      v = m.metrics.(fields{f});
      if (isempty(j) && !isnan(v)) || (!isempty(j) && abs(v - j) > eps(j))
        error('%s: metrics.%s = %.17g, metrics.json has %.17g', mat_file, fields{f}, v, j);
      end
    end
    printf('%s: %d columns of %d rows and %d metrics equal\n', files{k}, numel(header), ...
           rows(values), numel(fields));
  end
end

function names = dir_list(dir, pattern)
  d = dir_entries(fullfile(dir, pattern));
  names = sort({d.name});
end

function d = dir_entries(p)
  d = builtin('dir', p);
end

function line = fgetl_first(file)
  fid = fopen(file, 'r');
  line = fgetl(fid);
  fclose(fid);
end

% metrics.json's metrics of the controller (and channel) a .mat file names: "BRL" or
% "BRL (joint4)".
function m = json_metrics(info, label)
  tok = regexp(label, '^(.*) \((.*)\)$', 'tokens', 'once');
  if isempty(tok)
    name = label; channel = '';
  else
    name = tok{1}; channel = tok{2};
  end
  cs = info.controllers;
  if !iscell(cs)
    cs = num2cell(cs);
  end
  for i = 1:numel(cs)
    if strcmp(cs{i}.name, name)
      if isempty(channel)
        m = cs{i}.metrics;
        return;
      end
      chs = cs{i}.channels;
      if !iscell(chs)
        chs = num2cell(chs);
      end
      for j = 1:numel(chs)
        if strcmp(chs{j}.name, channel)
          m = chs{j}.metrics;
          return;
        end
      end
    end
  end
  error('metrics.json has no controller %s', label);
end
